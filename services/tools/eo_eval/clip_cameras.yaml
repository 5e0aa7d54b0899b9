# What is known of the cameras of shared/data/real_aircraft beyond the modality (dsaa-eo-eval
# --clip-config): each clip's block is read as a `detector` block over its modality's detector,
# as the system reads cameras[].detector (docs/eo_detection.md, "Evaluation on real video").
#
# IR_AIRPLANE_065 was recorded from the thermal camera's video output with its on-screen display
# burned in (dataset README: "camera on-screen overlay (text, logo)"): the palette name, heading
# and inclination, battery, REC, the maker's logo and the zoom line sit at fixed pixels in every
# frame. A camera that overlays its image is configured with those pixels excluded, as an
# airframe part in view would be. Rectangles measured on frames 100 and 250, 2 px margin.
IR_AIRPLANE_065:
  exclude_px:
    - {x: 30, y: 19, width: 60, height: 14}    # "WHITE HOT"
    - {x: 190, y: 18, width: 86, height: 16}   # heading, "W", inclination
    - {x: 285, y: 18, width: 30, height: 18}   # battery
    - {x: 288, y: 224, width: 27, height: 14}  # "REC"
    - {x: 265, y: 234, width: 50, height: 18}  # logo
    - {x: 2, y: 238, width: 34, height: 16}    # "I:1 V:0"
