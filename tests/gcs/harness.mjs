// Shared harness of the gcs_gateway node tests: arguments, free loopback ports, the gateway
// config, starting/stopping the gateway and the C++ DDS test driver, bounded waits.
import { spawn } from 'node:child_process'
import { createSocket } from 'node:dgram'
import { createServer } from 'node:net'
import { mkdirSync, writeFileSync, readFileSync, existsSync, rmSync } from 'node:fs'
import { join } from 'node:path'

export function parseArgs(argv) {
  const a = {}
  for (let i = 2; i + 1 < argv.length; i += 2) a[argv[i].replace(/^--/, '')] = argv[i + 1]
  for (const k of ['gateway', 'driver', 'qos', 'work', 'domain']) {
    if (!a[k]) throw new Error(`missing --${k}`)
  }
  return a
}

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms))

/** Polls `fn` every 100 ms until it returns a truthy value or `ms` pass (then throws `what`). */
export async function waitFor(what, fn, ms = 15000) {
  const end = Date.now() + ms
  while (Date.now() < end) {
    const v = await fn()
    if (v) return v
    await sleep(100)
  }
  throw new Error(`timed out after ${ms} ms waiting for ${what}`)
}

export async function freeTcpPort() {
  return new Promise((resolve, reject) => {
    const s = createServer()
    s.once('error', reject)
    s.listen(0, '127.0.0.1', () => {
      const p = s.address().port
      s.close(() => resolve(p))
    })
  })
}

export async function freeUdpPort() {
  return new Promise((resolve) => {
    const s = createSocket('udp4')
    s.bind(0, '127.0.0.1', () => {
      const p = s.address().port
      s.close(() => resolve(p))
    })
  })
}

const children = []
function stopAll() {
  for (const c of children) {
    if (c.exitCode === null && c.signalCode === null) {
      try { process.kill(c.pid, 'SIGKILL') } catch { /* already gone */ }
    }
  }
}
process.on('exit', stopAll)
for (const sig of ['SIGINT', 'SIGTERM']) process.on(sig, () => { stopAll(); process.exit(1) })

/** Starts a child whose output goes to `log`; the test process kills it on exit at the latest. */
export function start(cmd, args, log) {
  const c = spawn(cmd, args, { stdio: ['ignore', 'pipe', 'pipe'] })
  const chunks = []
  c.stdout.on('data', (d) => chunks.push(d))
  c.stderr.on('data', (d) => chunks.push(d))
  c.on('exit', () => writeFileSync(log, Buffer.concat(chunks)))
  c.output = () => Buffer.concat(chunks).toString()
  children.push(c)
  return c
}

/** SIGTERM, then waits up to 10 s for the exit code (SIGKILL after that). */
export async function stop(c) {
  if (c.exitCode !== null || c.signalCode !== null) return c.exitCode
  const done = new Promise((r) => c.once('exit', (code, sig) => r(code ?? 128)))
  c.kill('SIGTERM')
  const t = setTimeout(() => c.kill('SIGKILL'), 10000)
  const code = await done
  clearTimeout(t)
  return code
}

export function workDir(base, name) {
  const d = join(base, name)
  if (existsSync(d)) rmSync(d, { recursive: true, force: true })
  mkdirSync(d, { recursive: true })
  return d
}

/** Writes a gateway config for a test and returns its path. */
export function gatewayConfig(dir, { qos, gcsPort, bindPort, webPort, passphraseFile = '', rates = {}, gcsAddress = '127.0.0.1',
  name = 'gcs_gateway.yaml' }) {
  const r = { heartbeat: 2, attitude: 10, global_position_int: 5, adsb_vehicle: 4, collision: 4, sys_status: 2,
    statustext_max: 10, ...rates }
  const yaml = `service:
  name: gcs_gateway
dds:
  qos_file: ${qos}
gcs_gateway:
  system_id: 1
  component_id: 1
  link:
    bind_address: 127.0.0.1
    bind_port: ${bindPort}
    gcs_address: ${gcsAddress}
    gcs_port: ${gcsPort}
    signing_passphrase_file: "${passphraseFile}"
    require_signing: ${passphraseFile ? 'true' : 'false'}
  rates_hz:
${Object.entries(r).map(([k, v]) => `    ${k}: ${v}`).join('\n')}
  web:
    address: 127.0.0.1
    port: ${webPort}
    rate_hz: 5
`
  const p = join(dir, name)
  writeFileSync(p, yaml)
  return p
}

export function startDriver(args, dir, startS = 30) {
  const out = join(dir, 'commands.jsonl')
  writeFileSync(out, '')
  const c = start(args.driver, ['--domain', args.domain, '--qos', args.qos, '--commands-out', out,
    '--duration', '600', '--start-s', String(startS)], join(dir, 'driver.log'))
  c.commands = () => readFileSync(out, 'utf8').split('\n').filter((l) => l).map((l) => JSON.parse(l))
  return c
}

export function startGateway(args, dir, config) {
  return start(args.gateway, ['--config', config, '--domain', args.domain], join(dir, 'gateway.log'))
}

export async function status(webPort) {
  const r = await fetch(`http://127.0.0.1:${webPort}/status.json`)
  if (!r.ok) throw new Error(`/status.json: HTTP ${r.status}`)
  return r.json()
}

let failures = 0
export function check(cond, what) {
  if (cond) {
    console.log(`ok   ${what}`)
  } else {
    failures++
    console.log(`FAIL ${what}`)
  }
}
export function failed() { return failures }
