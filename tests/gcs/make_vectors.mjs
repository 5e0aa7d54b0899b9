// Prints MAVLink v2 byte vectors encoded by node-mavlink (an implementation independent of
// common/mavlink). Their hex is pasted into common/mavlink/test/*.cpp; rerun with
//   node tests/gcs/make_vectors.mjs
import { MavLinkProtocolV2, MavLinkPacketSignature, minimal, common } from 'node-mavlink'

const hex = (b) => Buffer.from(b).toString('hex')
const out = (name, buf) => console.log(`${name} ${hex(buf)}`)

const v = (sys, comp) => new MavLinkProtocolV2(sys, comp)

const hb = new minimal.Heartbeat()
hb.type = 1; hb.autopilot = 0; hb.baseMode = 1; hb.customMode = 0x12345678; hb.systemStatus = 4; hb.mavlinkVersion = 3
out('HEARTBEAT', v(1, 1).serialize(hb, 7))

const att = new common.Attitude()
att.timeBootMs = 123456; att.roll = 0.1; att.pitch = -0.05; att.yaw = 1.5; att.rollspeed = 0.01; att.pitchspeed = -0.02; att.yawspeed = 0.03
out('ATTITUDE', v(1, 1).serialize(att, 8))

const gpi = new common.GlobalPositionInt()
gpi.timeBootMs = 5000; gpi.lat = 414000000; gpi.lon = 21500000; gpi.alt = 1200500; gpi.relativeAlt = 1000000
gpi.vx = 5000; gpi.vy = -300; gpi.vz = 25; gpi.hdg = 9000
out('GLOBAL_POSITION_INT', v(1, 1).serialize(gpi, 9))

const cl = new common.CommandLong()
cl.targetSystem = 1; cl.targetComponent = 1; cl.command = 31012; cl.confirmation = 0
cl._param1 = 2; cl._param2 = 0; cl._param3 = 0; cl._param4 = 0; cl._param5 = 0; cl._param6 = 0; cl._param7 = 0
out('COMMAND_LONG', v(255, 190).serialize(cl, 3))

const ack = new common.CommandAck()
ack.command = 31012; ack.result = 0; ack.progress = 0; ack.resultParam2 = 0; ack.targetSystem = 255; ack.targetComponent = 190
out('COMMAND_ACK', v(1, 1).serialize(ack, 10))

const st = new common.StatusText()
st.severity = 4; st.text = 'radar: DEGRADED'; st.id = 0; st.chunkSeq = 0
out('STATUSTEXT', v(1, 1).serialize(st, 11))

const adsb = new common.AdsbVehicle()
adsb.ICAOAddress = 42; adsb.lat = 414100000; adsb.lon = 21600000; adsb.altitudeType = 1; adsb.altitude = 1300000
adsb.heading = 27000; adsb.horVelocity = 6000; adsb.verVelocity = -150; adsb.callsign = 'DSAA42'
adsb.emitterType = 0; adsb.tslc = 1; adsb.flags = 1 | 2 | 4 | 8 | 16; adsb.squawk = 0
out('ADSB_VEHICLE', v(1, 1).serialize(adsb, 12))

const col = new common.Collision()
col.src = 0; col.id = 42; col.action = 2; col.threatLevel = 2; col.timeToMinimumDelta = 25.5
col.altitudeMinimumDelta = -30; col.horizontalMinimumDelta = 150
out('COLLISION', v(1, 1).serialize(col, 13))

const ss = new common.SysStatus()
ss.onboardControlSensorsPresent = 0x04200020; ss.onboardControlSensorsEnabled = 0x04200020; ss.onboardControlSensorsHealth = 0x00200020
ss.load = 250; ss.voltageBattery = 65535; ss.currentBattery = -1; ss.batteryRemaining = -1; ss.dropRateComm = 12; ss.errorsComm = 3
ss.errorsCount1 = 0; ss.errorsCount2 = 0; ss.errorsCount3 = 0; ss.errorsCount4 = 0
ss.onboardControlSensorsPresentExtended = 0; ss.onboardControlSensorsEnabledExtended = 0; ss.onboardControlSensorsHealthExtended = 0
out('SYS_STATUS', v(1, 1).serialize(ss, 14))

// Signed COMMAND_LONG: key = SHA-256("dsaa-test"), link id 5, timestamp 123456789000 (10 us units;
// node-mavlink takes UNIX ms).
const key = MavLinkPacketSignature.key('dsaa-test')
console.log(`KEY ${hex(key)}`)
const p = new MavLinkProtocolV2(255, 190, MavLinkProtocolV2.IFLAG_SIGNED)
const buf = p.serialize(cl, 4)
out('COMMAND_LONG_SIGNED', p.sign(buf, 5, key, 1420070400000 + 1234567890))
