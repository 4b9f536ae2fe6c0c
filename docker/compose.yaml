# uabs in containers (docs/docker.md). Run from the project root or from docker/.
#
# The service (uabs serve), state in a named volume, a spool folder on the host:
#   docker compose -f docker/compose.yaml up -d --build
#   Drop task files into docker/spool (write under a hidden name, then rename: docs/service.md).
#
# The co-simulation (profile cosim): a SUMO server with two TraCI clients, cosim-client
# (tools/cosim_client.py, client 1) and uabs live (client 2), on the project's default network:
#   docker compose -f docker/compose.yaml --profile cosim up -d sumo uabs-live cosim-client
#   UABS_LIVE_WINDOWS=5 ...   stop uabs live after 5 windows (default 0: until the simulation ends)
#   UABS_IMAGE=uabs:smoke ... use another tag of the image (tools/docker_smoke.sh does)
#
# Every service runs the same image: its entrypoint is uabs; sumo and cosim-client replace it.
x-uabs-image: &uabs-image
  build:
    context: ..
    dockerfile: docker/Dockerfile
  image: ${UABS_IMAGE:-uabs}

services:
  uabs:
    <<: *uabs-image
    command: ["serve", "--state", "/state", "--spool", "/spool", "--settle", "1"]
    volumes:
      - uabs-state:/state
      - ./spool:/spool
      # Your own scenarios, read only (task files name them as /scenarios/...):
      - ./scenarios:/scenarios:ro
    stop_signal: SIGTERM
    stop_grace_period: 2m   # the current episode ends and a checkpoint is written
    restart: unless-stopped # after a crash the service resumes from its journal

  # The simulation: the bundled scenario (in the image) as a TraCI server that waits for two
  # clients and steps when both have asked for the step (client 1 first, then client 2).
  # Your own: mount it (./scenarios:/scenarios:ro) and replace the -c path.
  sumo:
    <<: *uabs-image
    profiles: ["cosim"]
    entrypoint: ["sumo"]
    command: ["-c", "/opt/uabs/sumo_scenarios/default/default.sumocfg",
              "--remote-port", "8813", "--num-clients", "2"]

  # The other program of the co-simulation (a network simulator, a signal controller in
  # real use): SUMO's Python client, stepping to the end of the simulation.
  cosim-client:
    <<: *uabs-image
    profiles: ["cosim"]
    depends_on: [sumo]
    entrypoint: ["python3", "/opt/uabs/tools/cosim_client.py"]
    command: ["--host", "sumo", "--port", "8813", "--order", "1"]

  # uabs live joins the server as client 2: it only reads and steps (docs/live.md).
  uabs-live:
    <<: *uabs-image
    profiles: ["cosim"]
    depends_on: [sumo]
    command: ["live", "--state", "/state", "--connect", "sumo:8813", "--client-order", "2",
              "--windows", "${UABS_LIVE_WINDOWS:-0}"]
    volumes:
      - uabs-live-state:/state
    stop_signal: SIGTERM
    stop_grace_period: 2m   # the live loop stops, the learner commits its checkpoint

volumes:
  uabs-state:
  uabs-live-state:
