// A minimal GCS made of node-mavlink (independent of common/mavlink): a UDP socket whose
// datagrams go through node-mavlink's splitter (CRC with CRC_EXTRA checked there) and parser,
// decoded with the common/minimal registries; and its encoder for COMMAND_LONG.
import { createSocket } from 'node:dgram'
import { PassThrough } from 'node:stream'
import {
  MavLinkPacketSplitter, MavLinkPacketParser, MavLinkProtocolV2, MavLinkPacketSignature, minimal, common,
} from 'node-mavlink'

const REGISTRY = { ...minimal.REGISTRY, ...common.REGISTRY }

export class Gcs {
  constructor(address = '127.0.0.1') {
    this.address = address
    this.packets = []     // { msgid, name, seq, sysid, compid, data, signed, signatureValid }
    this.crcErrors = 0
    this.unknown = 0
    this.key = null
    this.seq = 0
    this.input = new PassThrough()
    this.splitter = new MavLinkPacketSplitter({}, { onCrcError: () => { this.crcErrors++ } })
    this.input.pipe(this.splitter).pipe(new MavLinkPacketParser()).on('data', (p) => this.onPacket(p))
  }

  async open(port = 0) {
    this.sock = createSocket('udp4')
    this.sock.on('message', (msg) => this.input.write(msg))
    await new Promise((r) => this.sock.bind(port, this.address, r))
    this.port = this.sock.address().port
    return this
  }

  close() { this.sock.close() }

  onPacket(p) {
    const clazz = REGISTRY[p.header.msgid]
    if (!clazz) { this.unknown++; return }
    this.packets.push({
      msgid: p.header.msgid, name: clazz.MSG_NAME, seq: p.header.seq, sysid: p.header.sysid,
      compid: p.header.compid, data: p.protocol.data(p.payload, clazz), signed: !!p.signature,
      signatureValid: p.signature && this.key ? p.signature.matches(this.key) : null,
    })
  }

  of(name) { return this.packets.filter((p) => p.name === name) }

  /** COMMAND_LONG encoded by node-mavlink (sys 255, comp 190), signed when a key is given. */
  commandLong(command, params = [], { target = 1, key = null, linkId = 0, seq = null } = {}) {
    const c = new common.CommandLong()
    c.targetSystem = target
    c.targetComponent = 1
    c.command = command
    c.confirmation = 0
    for (let i = 0; i < 7; i++) c[`_param${i + 1}`] = params[i] ?? 0
    const proto = new MavLinkProtocolV2(255, 190, key ? MavLinkProtocolV2.IFLAG_SIGNED : 0)
    const buf = proto.serialize(c, seq ?? (this.seq++ & 0xff))
    return key ? proto.sign(buf, linkId, key) : buf
  }

  heartbeat() {
    const h = new minimal.Heartbeat()
    h.type = 6; h.autopilot = 8; h.baseMode = 0; h.customMode = 0; h.systemStatus = 4; h.mavlinkVersion = 3
    return new MavLinkProtocolV2(255, 190).serialize(h, this.seq++ & 0xff)
  }

  send(buf, port) {
    return new Promise((r, j) => this.sock.send(buf, port, '127.0.0.1', (e) => (e ? j(e) : r())))
  }

  static key(passphrase) { return MavLinkPacketSignature.key(passphrase) }
}
