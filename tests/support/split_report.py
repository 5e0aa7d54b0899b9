"""The checks of a recorded IP/RTT split encounter, shared by the tests that run the two boxes
apart (tests/compose/check_compose.py: podman containers; tests/netns/check_bad_link.py:
network namespaces over the link emulator). Reads dsaa-report's summary.json.

split_checks(summary, link_delay_ms) returns [(passed, what)]: every EO request on the firm
track answered, and the IP <-> RTT hops (the request as eo_detection on the IP box received it
from fusion on the RTT box, the answer as the recorder on the RTT box received it): within 5 ms
at p99 on a clean link (thesis table 2.3), at least the link's delay and under 5 ms at the median
on a link that delays by link_delay_ms.
"""


def split_checks(s, link_delay_ms=0.0, min_requests=100):
    eo, lat = s["eo"], s["eo_latency"]
    req, ans = lat["request_hop_at_eo_detection"], lat["measurement_hop"]
    hop = lambda h: f"p50 {h['p50_ms']:.2f} p99 {h['p99_ms']:.2f} max {h['max_ms']:.2f} ms"
    out = [(eo["requests"] > min_requests, f"EO requests on the firm track: {eo['requests']:.0f} (> {min_requests})"),
           (eo["unanswered"] == 0, f"every EO request answered ({eo['unanswered']:.0f} unanswered)")]
    if link_delay_ms == 0:
        total = lat["request_hop"]["n"] + ans["n"]
        out += [(req["n"] > min_requests and req["p99_ms"] < 5, f"RTT -> IP request hop: {hop(req)} (p99 < 5)"),
                (ans["n"] > min_requests and ans["p99_ms"] < 5, f"IP -> RTT answer hop: {hop(ans)} (p99 < 5)"),
                (lat["ip_rtt_messages_over_5ms"] <= 0.01 * total,
                 f"IP <-> RTT messages over 5 ms: {lat['ip_rtt_messages_over_5ms']:.0f} of {total} (<= 1 %)")]
    else:
        out.append((link_delay_ms <= req["p50_ms"] < 5,
                    f"RTT -> IP request hop over a {link_delay_ms:g} ms link: {hop(req)} (median in [{link_delay_ms:g}, 5))"))
    return out
