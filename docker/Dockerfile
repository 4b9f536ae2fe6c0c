# uabs in a container: Debian 12, the project's own install script (tools/install-deps.sh,
# the one the README and CI use) and a cmake build of the CLI. Build from the project root:
#   docker build -f docker/Dockerfile -t uabs .
# Run (docs/docker.md):
#   docker run --rm -v uabs-state:/state -v "$PWD/spool:/spool" uabs
FROM debian:12

ENV DEBIAN_FRONTEND=noninteractive \
    SUMO_HOME=/usr/share/sumo

WORKDIR /opt/uabs
# Dependencies first, so that a source change does not reinstall them.
COPY tools/install-deps.sh tools/install-deps.sh
RUN bash tools/install-deps.sh && rm -rf /var/lib/apt/lists/*

COPY . .
# UABS_ARCH=OFF: a portable binary (the image may run on another CPU than it was built on).
RUN cmake -S . -B /opt/uabs/build -DCMAKE_BUILD_TYPE=Release -DUABS_ARCH=OFF \
          -DUABS_BUILD_TESTS=OFF -DUABS_BUILD_BENCH=OFF \
 && cmake --build /opt/uabs/build -j"$(nproc)" --target uabs \
 && install -m 0755 /opt/uabs/build/uabs /usr/local/bin/uabs

# The state folder (journal, checkpoints, logs) and the spool users drop task files into.
VOLUME ["/state", "/spool"]
ENTRYPOINT ["uabs"]
CMD ["serve", "--state", "/state", "--spool", "/spool"]
