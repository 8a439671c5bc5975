# The whole graph in one process, the sensor side playing a real recording: HuPBA sequence 10 of
# the paper's authors (../shared/data), skeletons and faces, no depth images.
extends: hri.yaml
name: recording
hosts:
  local: {address: 127.0.0.1}
processes:
  main: {host: local}
placement: {default: main}
executor:
  mode: threaded
  trace: true
  seed: 1
