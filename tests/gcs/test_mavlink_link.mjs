// gcs_gateway over MAVLink, checked by node-mavlink (an independent implementation):
//  1. every message the gateway sends decodes with a valid CRC, sequence numbers run on, and
//     the content matches what the C++ driver published on DDS;
//  2. node-mavlink's COMMAND_LONG reaches DDS (dsaa/gcs/commands, recorded by the driver)
//     and gets its COMMAND_ACK;
//  3. malformed, out-of-range, unknown and unauthorised commands are refused and counted,
//     the gateway keeps running and still answers;
//  4. with a signing key, unsigned commands are refused, signed ones accepted, and the
//     telemetry is signed.
// Run by ctest (services/gcs_gateway/CMakeLists.txt). Loopback only.
import { readFileSync, writeFileSync } from 'node:fs'
import { join } from 'node:path'
import { createSocket } from 'node:dgram'
import {
  parseArgs, waitFor, sleep, freeTcpPort, freeUdpPort, workDir, gatewayConfig, startDriver, startGateway, stop,
  status, check, failed,
} from './harness.mjs'
import { Gcs } from './mavlink_gcs.mjs'

const MAV_CMD_USER_1 = 31010, MAV_CMD_USER_3 = 31012
const ACCEPTED = 0, TEMPORARILY_REJECTED = 1, DENIED = 2, UNSUPPORTED = 3

const args = parseArgs(process.argv)
const dir = workDir(args.work, 'mavlink_link')

async function ackFor(gcs, command, after) {
  return waitFor(`COMMAND_ACK for ${command}`, () =>
    gcs.packets.slice(after).find((p) => p.name === 'COMMAND_ACK' && p.data.command === command), 5000)
}

async function unsignedPhase(driver) {
  const gcs = await new Gcs().open()
  const bindPort = await freeUdpPort(), webPort = await freeTcpPort()
  const cfg = gatewayConfig(dir, { qos: args.qos, gcsPort: gcs.port, bindPort, webPort })
  const gw = startGateway(args, dir, cfg)
  try {
    await waitFor('ADSB_VEHICLE and COLLISION from the gateway', () =>
      gcs.of('ADSB_VEHICLE').length >= 4 && gcs.of('COLLISION').length >= 2 && gcs.of('STATUSTEXT').length >= 1, 30000)
    const expected = ['HEARTBEAT', 'SYS_STATUS', 'ATTITUDE', 'GLOBAL_POSITION_INT', 'ADSB_VEHICLE', 'COLLISION', 'STATUSTEXT']
    // ... and the navigation service's health reflected in SYS_STATUS (the driver's health
    // samples arrive in any order with the rest)
    const ahrs = () => (gcs.of('SYS_STATUS').at(-1)?.data.onboardControlSensorsPresent & 0x200000) !== 0
    await waitFor('every telemetry message, SYS_STATUS with the AHRS bit', () => expected.every((n) => gcs.of(n).length > 0) && ahrs(), 10000)
      .catch(() => {})  // the checks below name what is missing
    const names = new Set(gcs.packets.map((p) => p.name))
    for (const n of expected) {
      check(names.has(n), `node-mavlink decoded ${n} (${gcs.of(n).length} frames)`)
    }
    check(gcs.crcErrors === 0, `no CRC errors in ${gcs.packets.length} frames (got ${gcs.crcErrors})`)
    check(gcs.unknown === 0, 'no unknown message ids')
    check(gcs.packets.every((p) => p.sysid === 1 && p.compid === 1), 'all frames from system 1 component 1')
    let gaps = 0
    for (let i = 1; i < gcs.packets.length; i++) if (((gcs.packets[i - 1].seq + 1) & 0xff) !== gcs.packets[i].seq) gaps++
    check(gaps === 0, `sequence numbers consecutive mod 256 (${gaps} gaps)`)

    const hb = gcs.of('HEARTBEAT').at(-1).data
    check(hb.type === 1 && hb.mavlinkVersion === 3, `HEARTBEAT type FIXED_WING, mavlink_version 3`)
    const att = gcs.of('ATTITUDE').at(-1).data
    check(Math.abs(att.pitch - 0.02) < 1e-6 && Math.abs(att.yaw) < 1e-6, `ATTITUDE pitch 0.02 rad, yaw 0 (got ${att.pitch}, ${att.yaw})`)
    const gpi = gcs.of('GLOBAL_POSITION_INT').at(-1).data
    check(Math.abs(gpi.lat / 1e7 - 41.4) < 0.05 && Math.abs(gpi.lon / 1e7 - 2.15) < 0.01 && gpi.vx === 5000 && gpi.hdg === 0,
      `GLOBAL_POSITION_INT near 41.4 N 2.15 E, vx 50 m/s (got ${gpi.lat}, ${gpi.lon}, ${gpi.vx})`)
    const adsbIds = new Set(gcs.of('ADSB_VEHICLE').map((p) => p.data.ICAOAddress))
    check(adsbIds.has(3) && adsbIds.has(7) && !adsbIds.has(11), `ADSB_VEHICLE for firm tracks 3 and 7 only (got ${[...adsbIds]})`)
    const a3 = gcs.of('ADSB_VEHICLE').filter((p) => p.data.ICAOAddress === 3).at(-1).data
    // Track 3 is the southbound intruder ahead: north of own-ship, heading 180, 45 m/s.
    check(a3.lat > gpi.lat && a3.heading === 18000 && a3.horVelocity === 4500 && a3.callsign.startsWith('DSAA3'),
      `ADSB_VEHICLE 3 ahead, heading 180, 45 m/s, callsign DSAA3 (got ${a3.lat}, ${a3.heading}, ${a3.horVelocity}, '${a3.callsign}')`)
    const c3 = gcs.of('COLLISION').filter((p) => p.data.id === 3).at(-1)?.data
    check(c3 && c3.threatLevel >= 1 && c3.horizontalMinimumDelta > 100 && c3.horizontalMinimumDelta < 200,
      `COLLISION for track 3 with threat level and dcpa 150 m (got ${JSON.stringify(c3)})`)
    check(ahrs(), 'SYS_STATUS has the AHRS (navigation) bit present')

    // 2. Commands reach DDS and are acknowledged.
    let mark = gcs.packets.length
    await gcs.send(gcs.commandLong(MAV_CMD_USER_3, [2]), bindPort)
    let ack = await ackFor(gcs, MAV_CMD_USER_3, mark)
    check(ack.data.result === ACCEPTED && ack.data.targetSystem === 255 && ack.data.targetComponent === 190,
      `set_avoid_mode AUTO: COMMAND_ACK ACCEPTED to 255/190 (got ${ack.data.result})`)
    const onDds = await waitFor('SET_AVOID_MODE on dsaa/gcs/commands', () =>
      driver.commands().find((c) => c.command === 'SET_AVOID_MODE'), 5000)
    check(onDds.int_param === 2 && onDds.origin.includes('sys 255 comp 190'),
      `dsaa/gcs/commands got SET_AVOID_MODE int_param 2 from '${onDds.origin}'`)
    mark = gcs.packets.length
    await gcs.send(gcs.commandLong(MAV_CMD_USER_1), bindPort)
    ack = await ackFor(gcs, MAV_CMD_USER_1, mark)
    check(ack.data.result === ACCEPTED, 'start_test: COMMAND_ACK ACCEPTED')
    await waitFor('START_TEST on dsaa/gcs/commands', () => driver.commands().find((c) => c.command === 'START_TEST'), 5000)
    check(true, 'dsaa/gcs/commands got START_TEST')

    // 3. Refusals.
    mark = gcs.packets.length
    await gcs.send(gcs.commandLong(MAV_CMD_USER_3, [7]), bindPort)
    ack = await ackFor(gcs, MAV_CMD_USER_3, mark)
    check(ack.data.result === DENIED, `set_avoid_mode 7 (out of range): DENIED (got ${ack.data.result})`)
    mark = gcs.packets.length
    await gcs.send(gcs.commandLong(400, [1]), bindPort)
    ack = await ackFor(gcs, 400, mark)
    check(ack.data.result === UNSUPPORTED, `MAV_CMD 400 (not a DSAA command): UNSUPPORTED (got ${ack.data.result})`)
    mark = gcs.packets.length
    await gcs.send(gcs.commandLong(MAV_CMD_USER_1, [], { target: 9 }), bindPort)
    ack = await ackFor(gcs, MAV_CMD_USER_1, mark)
    check(ack.data.result === DENIED, `command for system 9: DENIED (got ${ack.data.result})`)
    const corrupt = Buffer.from(gcs.commandLong(31011))
    corrupt[14] ^= 0x5a  // payload bit flips: CRC no longer matches
    await gcs.send(corrupt, bindPort)
    await gcs.send(Buffer.from('this is not mavlink at all'), bindPort)
    await gcs.send(gcs.commandLong(MAV_CMD_USER_3, [1]).subarray(0, 20), bindPort)  // cut short
    // From another address on loopback: refused without an answer.
    const rogue = createSocket('udp4')
    await new Promise((r) => rogue.bind(0, '127.0.0.2', r))
    let rogueGotAnswer = false
    rogue.on('message', () => { rogueGotAnswer = true })
    await new Promise((r) => rogue.send(gcs.commandLong(MAV_CMD_USER_1), bindPort, '127.0.0.1', r))
    await gcs.send(gcs.heartbeat(), bindPort)
    const st = await waitFor('refusal counters in /status.json', async () => {
      const s = (await status(webPort)).link
      return s.parse_errors >= 3 && s.refused_source >= 1 && s.gcs_heartbeats >= 1 ? s : null
    }, 8000)
    check(st.parse_errors >= 3, `malformed datagrams counted (parse_errors ${st.parse_errors})`)
    check(st.refused_source === 1 && !rogueGotAnswer, `command from 127.0.0.2 refused, counted, unanswered`)
    check(st.cmd_denied === 2 && st.cmd_unsupported === 1 && st.cmd_accepted === 2,
      `command counters: accepted ${st.cmd_accepted}, denied ${st.cmd_denied}, unsupported ${st.cmd_unsupported}`)
    check(driver.commands().length === 2, `only the 2 accepted commands reached DDS (got ${driver.commands().length})`)
    rogue.close()
    // Health counters carry the same figures (the gateway's own dsaa/health sample).
    const h = await waitFor('gateway health with uplink counters', async () =>
      (await status(webPort)).health.find((x) => x.service === 'gcs_gateway' &&
        x.counters.some((c) => c.name === 'up.refused.source' && c.value >= 1)), 5000)
    check(!!h, 'gcs_gateway health has up.* counters')
    const logText = gw.output()
    check(/refused: not the configured GCS address/.test(logText) && /out of range/.test(logText) &&
      /bad_checksum/.test(logText), 'log lines name each refusal reason')

    // Still running and answering.
    check(gw.exitCode === null, 'gateway still running after bad input')
    mark = gcs.packets.length
    await gcs.send(gcs.commandLong(MAV_CMD_USER_3, [1]), bindPort)
    ack = await ackFor(gcs, MAV_CMD_USER_3, mark)
    check(ack.data.result === ACCEPTED, 'gateway still accepts a valid command')

    // 4. A burst of 10,000 junk datagrams does not swallow the next real command (the socket is
    // drained each tick from a 4 MiB buffer); a flood of valid commands is rate-limited, each
    // excess command answered TEMPORARILY_REJECTED and counted.
    const junk = Buffer.from('junk junk junk junk junk')
    for (let i = 0; i < 10000; i++) await gcs.send(junk, bindPort)
    mark = gcs.packets.length
    const sent = Date.now()
    await gcs.send(gcs.commandLong(MAV_CMD_USER_3, [1]), bindPort)
    ack = await ackFor(gcs, MAV_CMD_USER_3, mark)
    const waited = Date.now() - sent
    check(ack.data.result === ACCEPTED && waited < 2000, `the command after 10,000 junk datagrams: ACCEPTED in ${waited} ms`)
    const burst = await waitFor('junk counted', async () => {
      const s = (await status(webPort)).link
      return s.parse_errors + s.rx_dropped_kernel >= 10003 ? s : null
    }, 8000)
    check(burst.parse_errors + burst.rx_dropped_kernel >= 10003,
      `every junk datagram counted: parsed and refused ${burst.parse_errors}, dropped by the kernel ${burst.rx_dropped_kernel}`)
    await sleep(1200)  // the command bucket full again (5 at once, 5 per second)
    mark = gcs.packets.length
    const t12 = Date.now()
    for (let i = 0; i < 12; i++) await gcs.send(gcs.commandLong(MAV_CMD_USER_3, [1]), bindPort)
    // The bucket refills at 5/s while the 12 go out (slowly on a loaded machine): at most
    // 5 + 5 x (their spread in seconds, rounded up, plus the gateway's 20 ms tick) pass.
    const spreadS = (Date.now() - t12) / 1000 + 0.04
    const acks = await waitFor('12 COMMAND_ACKs', () => {
      const a = gcs.packets.slice(mark).filter((p) => p.name === 'COMMAND_ACK' && p.data.command === MAV_CMD_USER_3)
      return a.length >= 12 ? a : null
    }, 5000)
    const okN = acks.filter((a) => a.data.result === ACCEPTED).length
    const limitedN = acks.filter((a) => a.data.result === TEMPORARILY_REJECTED).length
    const maxOk = 5 + Math.ceil(5 * spreadS)
    check(okN >= 5 && okN <= maxOk && limitedN === 12 - okN && limitedN > 0,
      `12 commands in ${Math.round(spreadS * 1000)} ms: ${okN} ACCEPTED (at most ${maxOk}), ${limitedN} TEMPORARILY_REJECTED`)
    const lim = await waitFor('rate-limited counter', async () => {
      const s = (await status(webPort)).link
      return s.cmd_rate_limited >= limitedN ? s : null
    }, 5000)
    check(lim.cmd_rate_limited === limitedN, `cmd_rate_limited ${lim.cmd_rate_limited}`)
  } finally {
    const code = await stop(gw)
    check(code === 0, `gateway exits 0 on SIGTERM (got ${code})`)
    gcs.close()
  }
}


async function signedPhase() {
  const phrase = 'dsaa ground link test passphrase'
  const keyFile = join(dir, 'passphrase.txt')
  writeFileSync(keyFile, phrase + '\n')
  const key = Gcs.key(phrase)
  const gcs = await new Gcs().open()
  gcs.key = key
  const bindPort = await freeUdpPort(), webPort = await freeTcpPort()
  const cfg = gatewayConfig(dir, { qos: args.qos, gcsPort: gcs.port, bindPort, webPort, passphraseFile: keyFile })
  const gw = startGateway(args, dir, cfg)
  try {
    await waitFor('signed telemetry', () => gcs.of('ATTITUDE').length >= 3, 20000)
    check(gcs.packets.every((p) => p.signed && p.signatureValid), `all ${gcs.packets.length} telemetry frames signed with the key`)
    let mark = gcs.packets.length
    await gcs.send(gcs.commandLong(MAV_CMD_USER_3, [1]), bindPort)
    let ack = await ackFor(gcs, MAV_CMD_USER_3, mark)
    check(ack.data.result === DENIED, `unsigned command with a key configured: DENIED (got ${ack.data.result})`)
    mark = gcs.packets.length
    await gcs.send(gcs.commandLong(MAV_CMD_USER_3, [1], { key: Gcs.key('wrong passphrase') }), bindPort)
    ack = await ackFor(gcs, MAV_CMD_USER_3, mark)
    check(ack.data.result === DENIED, 'command signed with another key: DENIED')
    mark = gcs.packets.length
    await gcs.send(gcs.commandLong(MAV_CMD_USER_3, [1], { key }), bindPort)
    ack = await ackFor(gcs, MAV_CMD_USER_3, mark)
    check(ack.data.result === ACCEPTED && ack.signed && ack.signatureValid, 'signed command: ACCEPTED, ACK signed')
    // /status.json is a snapshot taken at the web rate: wait for the one after the refusals.
    const s = await waitFor('signing refusals in /status.json', async () => {
      const l = (await status(webPort)).link
      return l.refused_unsigned >= 1 && l.refused_signature >= 1 ? l : null
    }, 8000)
    check(s.refused_unsigned === 1 && s.refused_signature === 1, `signing refusals counted (unsigned ${s.refused_unsigned}, bad ${s.refused_signature})`)
  } finally {
    await stop(gw)
    gcs.close()
  }
}

// A bad config stops the gateway at startup with exit code 2 and a line naming file and key.
async function badConfigPhase() {
  const cfg = gatewayConfig(dir, { qos: args.qos, gcsPort: 14550, bindPort: 0, webPort: 0, gcsAddress: '300.1.2.3',
    name: 'bad.yaml' })
  const gw = startGateway(args, dir, cfg)
  const code = await waitFor('gateway exit on a bad config', () => (gw.exitCode !== null ? { code: gw.exitCode } : null), 20000)
  check(code.code === 2 && /bad\.yaml: key 'gcs_gateway\.link\.gcs_address': '300\.1\.2\.3' is not an IPv4 address/.test(gw.output()),
    `bad gcs_address refused at startup (exit ${code.code}: ${gw.output().trim().split('\n').at(-1)})`)
  // Signed by default: no passphrase file and no explicit require_signing: false is refused.
  const unsignedCfg = gatewayConfig(dir, { qos: args.qos, gcsPort: 14550, bindPort: 0, webPort: 0, name: 'unsigned.yaml' })
  writeFileSync(unsignedCfg, readFileSync(unsignedCfg, 'utf8').replace(/\n    require_signing: false/, ''))
  const gw2 = startGateway(args, dir, unsignedCfg)
  const code2 = await waitFor('gateway exit on an unsigned link', () => (gw2.exitCode !== null ? { code: gw2.exitCode } : null), 20000)
  check(code2.code === 2 && /unsigned\.yaml: key 'gcs_gateway\.link\.signing_passphrase_file': empty: the link is signed by default/.test(gw2.output()),
    `an unsigned link without require_signing: false refused (exit ${code2.code}: ${gw2.output().trim().split('\n').at(-1)})`)
}

const driver = startDriver(args, dir, 30)
try {
  await badConfigPhase()
  await unsignedPhase(driver)
  await signedPhase()
} catch (e) {
  check(false, `test error: ${e.message}`)
} finally {
  await stop(driver)
}
console.log(failed() ? `${failed()} check(s) failed (logs in ${dir})` : 'all checks passed')
process.exit(failed() ? 1 : 0)
