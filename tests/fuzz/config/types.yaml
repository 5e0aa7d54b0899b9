a: &x [1, 2, 3]
b: *x
c: {d: 0x1F, e: 017, f: 1e3, g_deg: 90, h: .nan, i: -.inf, j: true}
list:
  - {k: 1}
  - {k: 2.5}
