// The web monitor in headless Chromium (Debian's /usr/bin/chromium, driven by playwright-core):
// while the C++ driver plays the head-on encounter on DDS, tracks appear on the plan-position
// display and move, the alert table climbs to a warning, health rows, EO answers and search-
// window crops show up; a screenshot is saved in the work folder (--screenshot FILE elsewhere:
// docs/gcs.md refreshes docs/images/gcs_monitor.png that way).
import { chromium } from 'playwright-core'
import { createServer } from 'node:http'
import { mkdtempSync, rmSync, statSync } from 'node:fs'
import { tmpdir } from 'node:os'
import { join } from 'node:path'
import {
  parseArgs, freeTcpPort, freeUdpPort, workDir, gatewayConfig, startDriver, startGateway, stop, check, failed, status,
  waitFor,
} from './harness.mjs'
import { Gcs } from './mavlink_gcs.mjs'

const args = parseArgs(process.argv)
const dir = workDir(args.work, 'monitor_page')
const screenshot = args.screenshot || join(dir, 'gcs_monitor.png')

// Joins the encounter 30 s in: corrective alerts at once, the warning about 8 s later.
const driver = startDriver(args, dir, 30)
const gcs = await new Gcs().open()
const webPort = await freeTcpPort()
const gw = startGateway(args, dir, gatewayConfig(dir, { qos: args.qos, gcsPort: gcs.port, bindPort: await freeUdpPort(), webPort }))
const profile = mkdtempSync(join(tmpdir(), 'dsaa-gcs-chromium-'))
let context
try {
  context = await chromium.launchPersistentContext(profile, {
    executablePath: '/usr/bin/chromium',
    headless: true,
    viewport: { width: 1240, height: 1040 },
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking',
      '--disable-component-update', '--disable-sync', '--no-first-run'],
  })
  const page = context.pages()[0] || (await context.newPage())
  const errors = []
  page.on('pageerror', (e) => errors.push(e.message))
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()) })
  let loaded = false
  for (let i = 0; i < 50 && !loaded; i++) {  // the gateway needs a moment to listen
    try {
      await page.goto(`http://127.0.0.1:${webPort}/`, { timeout: 5000 })
      loaded = true
    } catch { await new Promise((r) => setTimeout(r, 200)) }
  }
  check(loaded, 'page served by the gateway')
  await page.waitForSelector('#link.on', { timeout: 15000 })
  check(true, 'WebSocket connected')

  await page.waitForSelector('#ppi g.track[data-id="3"]', { timeout: 20000 })
  await page.waitForSelector('#ppi g.track[data-id="7"]', { timeout: 5000 })
  check(true, 'firm tracks 3 and 7 on the plan-position display')
  const tentative = await page.locator('#ppi g.track[data-id="11"]').getAttribute('data-status').catch(() => null)
  check(tentative === 'TENTATIVE', `tentative track 11 drawn as tentative (got ${tentative})`)
  const rings = await page.locator('#ppi g.ring').count()
  check(rings === 4, `4 range rings (got ${rings})`)
  const before = await page.locator('#ppi g.track[data-id="3"]').getAttribute('transform')
  await page.waitForTimeout(2000)
  const after = await page.locator('#ppi g.track[data-id="3"]').getAttribute('transform')
  check(before !== after, `track 3 moves as the encounter runs (${before} -> ${after})`)

  await page.waitForSelector('#alerts tr[data-id="3"][data-alert="2"], #alerts tr[data-id="3"][data-alert="3"]', { timeout: 10000 })
  check(true, 'alert row for track 3 (corrective or warning)')
  await page.waitForSelector('#alerts tr[data-id="3"][data-alert="3"]', { timeout: 20000 })
  const badge = await page.locator('#max-alert').textContent()
  check(/warning/.test(badge), `warning alert shown in the header (got '${badge}')`)
  const row = await page.locator('#alerts tr[data-id="3"]').innerText()
  const cells = row.split('\t')
  check(Math.abs(Number(cells[3]) - 150) <= 1, `track 3 dCPA 150 m in the alert table (row '${row.replace(/\t/g, ' | ')}')`)
  // The driver publishes the command every fifth cycle, the threats every cycle: the warning
  // row can be on the page before the command that answers it, so wait for it (bounded).
  await page.waitForFunction(() => /ESCAPE vs track 3/.test(document.querySelector('#command')?.textContent ?? ''),
    null, { timeout: 5000 }).catch(() => {})
  const cmd = await page.locator('#command').textContent()
  check(/ESCAPE vs track 3/.test(cmd), `escape command shown ('${cmd.slice(0, 60)}…')`)

  for (const s of ['navigation', 'radar', 'fusion', 'eo_detection', 'avoidance', 'gcs_gateway']) {
    const n = await page.locator(`#health tr[data-service="${s}"]`).count()
    check(n === 1, `health row for ${s}`)
  }
  const fovs = await page.locator('#azel g.fov').count()
  check(fovs === 4, `4 camera fields of view on the az/el view (got ${fovs})`)
  await page.waitForSelector('#azel path.eo', { timeout: 10000 })
  check(true, 'EO answers on the az/el view')
  await page.waitForSelector('#windows canvas', { timeout: 10000 })
  // The crop's target is dark on a bright sky: the centre pixel must be darker than a corner.
  const contrast = await page.evaluate(() => {
    const c = document.querySelector('#windows canvas')
    const ctx = c.getContext('2d')
    const mid = ctx.getImageData(Math.floor(c.width / 2) - 1, Math.floor(c.height / 2) - 1, 1, 1).data[0]
    const corner = ctx.getImageData(2, 2, 1, 1).data[0]
    return { mid, corner }
  })
  check(contrast.corner - contrast.mid > 40, `EO window crop drawn (centre ${contrast.mid}, corner ${contrast.corner})`)
  check(errors.length === 0, `no page errors (${errors.join('; ')})`)

  await page.screenshot({ path: screenshot, fullPage: true })
  check(statSync(screenshot).size > 20000, `screenshot saved to ${screenshot}`)

  // The page's own use of the server is never refused; a page from another origin (a second
  // local server, as any site the operator opens would be) cannot open the live feed.
  const webCounters = async () => Object.fromEntries(((await status(webPort)).health
    .find((h) => h.service === 'gcs_gateway')?.counters ?? []).map((c) => [c.name, c.value]))
  const refusedByPage = Object.keys(await webCounters()).filter((k) => k.startsWith('web.refused.'))
  check(refusedByPage.length === 0, `the page caused no refusals (${refusedByPage.join(', ')})`)
  const foreign = createServer((req, res) => {
    res.writeHead(200, { 'Content-Type': 'text/html' })
    res.end(`<script>const ws = new WebSocket('ws://127.0.0.1:${webPort}/ws')
      ws.onopen = () => { window.result = 'open' }
      ws.onerror = () => { window.result = 'refused' }</script>`)
  })
  await new Promise((r) => foreign.listen(0, '127.0.0.1', r))
  try {
    const other = await context.newPage()
    await other.goto(`http://127.0.0.1:${foreign.address().port}/`, { timeout: 5000 })
    await other.waitForFunction(() => window.result !== undefined, null, { timeout: 10000 })
    const result = await other.evaluate(() => window.result)
    check(result === 'refused', `WebSocket from a foreign origin refused (got ${result})`)
    await waitFor('web.refused.origin in the gateway health', async () => (await webCounters())['web.refused.origin'] >= 1)
    check(true, 'foreign origin counted as web.refused.origin')
  } finally {
    foreign.close()
  }
} catch (e) {
  check(false, `test error: ${e.message}`)
} finally {
  if (context) await context.close()
  rmSync(profile, { recursive: true, force: true })
  await stop(gw)
  await stop(driver)
  gcs.close()
}
console.log(failed() ? `${failed()} check(s) failed (logs in ${dir})` : 'all checks passed')
process.exit(failed() ? 1 : 0)
