// gcs_gateway — the ground link: MAVLink v2 telemetry to the GCS over UDP, GCS commands back
// onto DDS, and the live web monitor. README.md in this folder; protocol in docs/gcs.md.
#include "dsaa/runtime/service.hpp"
#include "gateway.hpp"

int main(int argc, char** argv) {
  return dsaa::runtime::run_service(argc, argv, "gcs_gateway", [](dsaa::runtime::Service& svc) {
    auto cfg = dsaa::gcs::load_gateway_config(svc);
    const double tick_hz = cfg.tick_hz;
    dsaa::gcs::Gateway gateway(svc, std::move(cfg));
    svc.set_state(dsaa::runtime::State::Running);
    svc.run_at(tick_hz, [&] { gateway.tick(); });
  });
}
