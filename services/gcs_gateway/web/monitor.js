// DSAA ground-station monitor: draws the gateway's WebSocket snapshots with d3.
// Snapshot fields are documented in docs/gcs.md ("Web monitor").
/* global d3 */
'use strict'

const ALERT_COLOUR = ['#6fa8dc', '#f1c21b', '#ff8c1a', '#ff3030']
const ALERT_NAME = ['none', 'preventive', 'corrective', 'warning']
const fmt = (v, d = 0) => (v === null || v === undefined || Number.isNaN(v) ? '–' : Number(v).toFixed(d))

// ---------- plan-position display ----------
const PPI = { size: 520, r: 240 }
const ppi = d3.select('#ppi')
const ppiG = ppi.append('g').attr('transform', `translate(${PPI.size / 2},${PPI.size / 2})`)
const ringsG = ppiG.append('g').attr('class', 'rings')
const tracksG = ppiG.append('g').attr('class', 'tracks')
const ownG = ppiG.append('g').attr('class', 'ownship')
ownG.append('path').attr('d', 'M0,-10 L6,8 L0,4 L-6,8 Z').attr('fill', '#ffffff')
ownG.append('line').attr('class', 'hdg').attr('y2', -40).attr('stroke', '#ffffff').attr('stroke-dasharray', '3,3')

function drawPpi(s) {
  const maxR = Math.max(...s.rings_m)
  const k = PPI.r / maxR  // px per metre
  const rings = ringsG.selectAll('g.ring').data(s.rings_m, (d) => d)
  const enter = rings.enter().append('g').attr('class', 'ring')
  enter.append('circle').attr('fill', 'none').attr('stroke', '#33475c')
  enter.append('text').attr('text-anchor', 'middle')
  rings.merge(enter).select('circle').attr('r', (d) => d * k)
  rings.merge(enter).select('text').attr('y', (d) => -d * k - 2).text((d) => (d >= 1000 ? `${d / 1000} km` : `${d} m`))
  rings.exit().remove()
  ringsG.selectAll('text.n').data([0]).enter().append('text').attr('class', 'n').attr('x', 6).attr('y', -PPI.r + 14).text('N')

  if (s.own) ownG.attr('transform', `rotate(${s.own.heading_deg})`)
  // Tracks: east right, north up; relative positions in metres. Velocity leader = 30 s.
  const visible = s.tracks.filter((t) => Math.hypot(t.n, t.e) <= maxR * 1.05)
  const sel = tracksG.selectAll('g.track').data(visible, (d) => d.id)
  const te = sel.enter().append('g').attr('class', 'track')
  te.append('line').attr('class', 'leader')
  te.append('circle').attr('r', 6)
  te.append('text').attr('x', 9).attr('y', -6)
  const all = sel.merge(te)
  all.attr('data-id', (d) => d.id).attr('data-alert', (d) => d.alert).attr('data-status', d => d.status)
    .attr('transform', (d) => `translate(${d.e * k},${-d.n * k})`)
  all.select('circle')
    .attr('fill', (d) => (d.status === 'TENTATIVE' ? 'none' : ALERT_COLOUR[d.alert] || '#888'))
    .attr('stroke', (d) => ALERT_COLOUR[d.alert] || '#888').attr('stroke-width', 2)
  all.select('line.leader').attr('x2', (d) => d.ve * 30 * k).attr('y2', (d) => -d.vn * 30 * k)
    .attr('stroke', (d) => ALERT_COLOUR[d.alert] || '#888')
  all.select('text').text((d) => `${d.id}${d.status === 'TENTATIVE' ? '?' : ''} ${fmt(d.range_m / 1000, 1)} km`)
  sel.exit().remove()
  d3.select('#own').text(s.own
    ? `own-ship ${fmt(s.own.lat_deg, 5)}° ${fmt(s.own.lon_deg, 5)}° ${fmt(s.own.alt_m)} m, heading ${fmt(s.own.heading_deg)}°, ` +
      `pitch ${fmt(s.own.pitch_deg, 1)}°, roll ${fmt(s.own.roll_deg, 1)}°, ${s.tracks.length} tracks`
    : 'no navigation yet')
}

// ---------- azimuth / elevation view ----------
const AE = { w: 640, h: 300, m: { l: 36, r: 8, t: 8, b: 24 } }
const azel = d3.select('#azel')
const x = d3.scaleLinear().domain([-120, 120]).range([AE.m.l, AE.w - AE.m.r])
const y = d3.scaleLinear().domain([-30, 30]).range([AE.h - AE.m.b, AE.m.t])
azel.append('g').attr('transform', `translate(0,${AE.h - AE.m.b})`).call(d3.axisBottom(x).ticks(12))
azel.append('g').attr('transform', `translate(${AE.m.l},0)`).call(d3.axisLeft(y).ticks(6))
const fovG = azel.append('g'), aeTracksG = azel.append('g'), eoG = azel.append('g')

function drawAzel(s) {
  const f = fovG.selectAll('g.fov').data(s.cameras, (d) => d.id)
  const fe = f.enter().append('g').attr('class', 'fov')
  fe.append('rect').attr('fill', 'rgba(120,160,220,0.08)').attr('stroke', '#5577aa')
  fe.append('text')
  f.merge(fe).select('rect')
    .attr('x', (d) => x(d.az_deg - d.hfov_deg / 2)).attr('y', (d) => y(d.el_deg + d.vfov_deg / 2))
    .attr('width', (d) => x(d.az_deg + d.hfov_deg / 2) - x(d.az_deg - d.hfov_deg / 2))
    .attr('height', (d) => y(d.el_deg - d.vfov_deg / 2) - y(d.el_deg + d.vfov_deg / 2))
  f.merge(fe).select('text').attr('x', (d) => x(d.az_deg - d.hfov_deg / 2) + 2)
    .attr('y', (d) => y(d.el_deg + d.vfov_deg / 2) + 10).text((d) => d.id)
  f.exit().remove()

  const t = aeTracksG.selectAll('g.aetrack').data(s.tracks, (d) => d.id)
  const te = t.enter().append('g').attr('class', 'aetrack')
  te.append('ellipse').attr('fill', 'none')
  te.append('text').attr('x', 6).attr('y', -6)
  const ta = t.merge(te).attr('data-id', (d) => d.id).attr('transform', (d) => `translate(${x(d.az_deg)},${y(d.el_deg)})`)
  ta.select('ellipse').attr('stroke', (d) => ALERT_COLOUR[d.alert])
    .attr('rx', (d) => Math.max(3, Math.abs(x(3 * d.az_sigma_deg) - x(0))))
    .attr('ry', (d) => Math.max(3, Math.abs(y(0) - y(3 * d.el_sigma_deg))))
  ta.select('text').text((d) => d.id)
  t.exit().remove()

  const answers = s.eo.filter((e) => e.status === 'DETECTED' && e.az_deg !== null)
  const e = eoG.selectAll('path.eo').data(answers, (d) => d.request_id)
  e.enter().append('path').attr('class', 'eo').attr('d', 'M-4,-4L4,4M-4,4L4,-4').attr('stroke', '#6fdc8c')
    .merge(e).attr('transform', (d) => `translate(${x(d.az_deg)},${y(d.el_deg)})`)
    .attr('opacity', (d) => Math.max(0.2, 1 - d.age_s / 10))
  e.exit().remove()
}

// ---------- tables ----------
function drawAlerts(s) {
  const rows = d3.select('#alerts tbody').selectAll('tr').data(
    [...s.threats].sort((a, b) => b.alert - a.alert || a.tcpa_s - b.tcpa_s), (d) => d.id)
  const re = rows.enter().append('tr')
  rows.merge(re).attr('data-id', (d) => d.id).attr('data-alert', (d) => d.alert).attr('class', (d) => `alert-${d.alert}`)
    .html((d) => `<td>${d.id}</td><td>${d.alert_name}</td><td>${fmt(d.tcpa_s, 1)}</td><td>${fmt(d.dcpa_m)}</td>` +
      `<td>${fmt(d.vcpa_m)}</td><td>${fmt(d.hsep_m)}</td><td>${fmt(d.vsep_m)}</td><td>${fmt(d.taumod_s, 1)}</td>` +
      `<td>${d.bubble ? 'yes' : ''}</td>`)
  rows.exit().remove()
  const m = d3.select('#max-alert').attr('class', `badge alert-${s.max_alert}`)
  m.text(s.max_alert ? `ALERT: ${ALERT_NAME[s.max_alert]}` : 'no alert')
  const c = s.command
  d3.select('#command').text(c
    ? `avoidance ${c.mode}: ${c.active ? `ESCAPE vs track ${c.track_id} — speed ${fmt(c.speed_mps)} m/s, ` +
      `flight path ${fmt(c.flight_path_deg, 1)}°, track ${fmt(c.track_deg)}°, predicted miss ${fmt(c.miss_m)} m (${c.reason})`
      : 'no escape commanded'}` : 'no avoidance command yet')
  d3.select('#mode').text(c ? `avoid mode ${c.mode}` : '')
}

function drawHealth(s) {
  const rows = d3.select('#health tbody').selectAll('tr').data(s.health, (d) => d.service)
  const re = rows.enter().append('tr')
  rows.merge(re).attr('data-service', (d) => d.service).attr('class', (d) => (d.age_s > 3 ? 'stale' : ''))
    .html((d) => `<td>${d.service}</td><td class="state-${d.state}">${d.state}</td><td>${fmt(d.cpu, 1)}</td>` +
      `<td>${fmt(d.rss_mb)}</td><td>${fmt(d.age_s, 1)}</td><td>${d.message}</td>`)
  rows.exit().remove()
  const l = s.link
  d3.select('#linkstats').text(`GCS ${l.gcs}${l.signed ? ' (signed)' : ''}: ${l.frames} frames in, ` +
    `${l.cmd_accepted} commands accepted, ${l.cmd_denied} denied, ${l.cmd_unsupported} unsupported, ` +
    `${l.parse_errors} malformed, ${l.refused_source} from other addresses, ` +
    `${l.refused_unsigned + l.refused_signature} signature refusals`)
}

function drawEo(s) {
  const rows = d3.select('#eo tbody').selectAll('tr').data(s.eo.slice(-12).reverse(), (d) => d.request_id)
  rows.enter().append('tr').merge(rows)
    .html((d) => `<td>${d.request_id}</td><td>${d.track_id}</td><td>${d.camera}</td><td>${d.status}</td>` +
      `<td>${fmt(d.az_deg, 2)}</td><td>${fmt(d.el_deg, 2)}</td>`)
  rows.exit().remove()
  const figs = d3.select('#windows').selectAll('figure').data(s.windows, (d) => d.request_id)
  const fe = figs.enter().append('figure')
  fe.append('canvas')
  fe.append('figcaption')
  fe.each(function (d) {
    const scale = 3
    const canvas = d3.select(this).select('canvas').attr('width', d.width * scale).attr('height', d.height * scale)
      .attr('data-request', d.request_id).node()
    const ctx = canvas.getContext('2d')
    const raw = atob(d.pixels_b64)
    const img = ctx.createImageData(d.width, d.height)
    for (let i = 0; i < d.width * d.height; i++) {
      const v = raw.charCodeAt(i)
      img.data[4 * i] = v; img.data[4 * i + 1] = v; img.data[4 * i + 2] = v; img.data[4 * i + 3] = 255
    }
    const tmp = document.createElement('canvas')
    tmp.width = d.width; tmp.height = d.height
    tmp.getContext('2d').putImageData(img, 0, 0)
    ctx.imageSmoothingEnabled = false
    ctx.drawImage(tmp, 0, 0, d.width * scale, d.height * scale)
    if (d.cu !== null && d.cv !== null) {
      ctx.strokeStyle = '#ff3030'
      ctx.strokeRect(d.cu * scale - 6, d.cv * scale - 6, 12, 12)
    }
    d3.select(this).select('figcaption').text(`#${d.request_id} trk ${d.track_id} ${d.camera} ${d.status}`)
  })
  figs.exit().remove()
}

function render(s) {
  if (!s.rings_m) return  // the empty snapshot before the first tick
  const sim = s.sim
  d3.select('#scenario').text(sim ? `test ${sim.scenario}: ${sim.state} ${fmt(sim.sim_time_s, 1)} / ${fmt(sim.duration_s)} s` : 'no test')
  drawPpi(s)
  drawAzel(s)
  drawAlerts(s)
  drawHealth(s)
  drawEo(s)
  document.body.dataset.updates = String(Number(document.body.dataset.updates || 0) + 1)
}

function connect() {
  const ws = new WebSocket(`ws://${location.host}/ws`)
  ws.onopen = () => d3.select('#link').attr('class', 'badge on').text('live')
  ws.onclose = () => {
    d3.select('#link').attr('class', 'badge off').text('reconnecting…')
    setTimeout(connect, 1000)
  }
  ws.onmessage = (ev) => {
    try {
      render(JSON.parse(ev.data))
    } catch (e) {
      console.error('snapshot not drawn:', e)
    }
  }
}
connect()
