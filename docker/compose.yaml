# uabs serve with its state in a named volume and a spool folder on the host.
#   docker compose -f docker/compose.yaml up --build
# Drop task files into ./spool (write under a hidden name, then rename: docs/service.md).
services:
  uabs:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: uabs
    command: ["serve", "--state", "/state", "--spool", "/spool", "--settle", "1"]
    volumes:
      - uabs-state:/state
      - ./spool:/spool
      # Your own scenarios, read only (task files name them as /scenarios/...):
      - ./scenarios:/scenarios:ro
    stop_signal: SIGTERM
    stop_grace_period: 2m   # the current episode ends and a checkpoint is written
    restart: unless-stopped # after a crash the service resumes from its journal
volumes:
  uabs-state:
