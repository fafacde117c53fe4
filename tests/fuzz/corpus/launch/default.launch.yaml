# The default launch file until the search exists: a synthetic camera and a frame-rate monitor
# in one container, sharing frames zero-copy.
executor: {threads: 2}
log_level: info
components:
  - name: camera
    class: lookout::demo::SyntheticCamera
    parameters: {width: 320, height: 240, rate: 30.0}
    remappings: {image_raw: /camera/image_raw}
  - name: monitor
    class: lookout::demo::FrameRateMonitor
    parameters: {report_period: 1.0}
    remappings: {image: /camera/image_raw}
