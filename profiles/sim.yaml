# The embedded default: the whole graph in one process on this machine (README's first command).
# Until the simulator lands (issue 5) the sensor side plays a real recording from ../shared/data.
extends: hri.yaml
name: sim
hosts:
  local: {address: 127.0.0.1}
processes:
  main: {host: local}
placement: {default: main}
operators:
  actuation:
    params:
      speech_dir: ../out/speech   # the robot's utterances, as WAV files (no audio device needed)
executor:
  mode: threaded       # one thread per operator, steady clock; `deixis run --fast` is single-threaded
  trace: true          # per-hop stamps in every header, for deadlines and profiling
  seed: 1
