# The embedded default: the whole graph in one process on this machine, on the simulated sensor
# (profiles/scenarios/default.yaml) and the simulated robot (README's first command).
extends: hri.yaml
name: sim
hosts:
  local: {address: 127.0.0.1}
processes:
  main: {host: local}
placement: {default: main}
operators:
  ingest:
    params:
      source: sim
      scenario: scenarios/default.yaml
      depth_rate_hz: 5             # Hz; the segmenter averages the last 8 still frames (1.6 s)
      truth: ../out/ground_truth.json   # what the simulated user did and meant, beside the run
  actuation:
    params:
      speech_out: auto             # the sound card when there is one, else WAV files in speech_dir
      speech_dir: ../out/speech
executor:
  mode: threaded       # one thread per operator, steady clock; `deixis run --fast` is single-threaded
  trace: true          # per-hop stamps in every header, for deadlines and profiling
  seed: 1
