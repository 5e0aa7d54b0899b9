# radar_sim: plots from truth, served over TCP in the radar plot protocol.
# Every key is documented in docs/radar.md; figures after thesis 2.2.2 and table 1.1.
service:
  name: radar_sim
dds:
  qos_file: ../qos/dsaa_qos.xml
topics:
  truth: dsaa/sim/truth
radar_sim:
  listen_address: 127.0.0.1   # loopback by default; 0.0.0.0 to serve another host
  listen_port: 47100
  status_period_s: 0.5        # status/heartbeat frame period
  seed: 1                     # radar model random seed (same seed + same truth = same plots)
  max_client_queue_bytes: 1000000  # a client that falls this far behind is dropped
  rcs_m2:                     # radar cross section per SimTruth aircraft type, Ka band
    vla: 1.0
    airliner: 100.0
    helicopter: 10.0
    generic: 2.0
  model:
    azimuth_limit_deg: 110.0      # field of regard, BRF (table 1.1)
    elevation_limit_deg: 15.0
    min_range_m: 50.0             # blind range of the pulsed radar
    max_range_m: 10000.0          # instrumented range
    scan_period_s: 1.0            # one azimuth sweep: <= 1 useful detection per target per s
    range_cell_m: 20.0            # range resolution (table 1.1)
    range_noise_sigma_m: 5.0      # Gaussian range noise before quantisation to the cell
    azimuth_sigma_deg: 1.7        # angular accuracy (thesis 6: 1.7 deg)
    elevation_sigma_deg: 1.7
    range_rate_sigma_mps: 1.0
    beamwidth_deg: 3.0            # targets in one range cell closer than this merge
    false_alarm_probability: 1.0e-6   # detection threshold T = -ln(Pfa)
    pd50_range_m: 5000.0          # Pd = 0.5 for the reference RCS (a VLA to ~5 km)
    reference_rcs_m2: 1.0
    clutter_plots_per_scan: 2.0   # Poisson mean of false ground plots at 0 m above ground
    clutter_scale_height_m: 300.0 # the mean decays as exp(-height / this)
    clutter_max_range_m: 3000.0
    clutter_snr_mean_db: 10.0
    clutter_snr_sigma_db: 3.0
