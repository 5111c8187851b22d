# pipetrace's dev container: Debian 12, the system pipetrace is built and tested on, so a
# student on macOS, Windows or another Linux gets the machine the course's kits were built for.
# The packages themselves are installed by tools/deps when the container is created
# (devcontainer.json's postCreateCommand): one list of them, in tools/deps.
FROM debian:12
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends ca-certificates git sudo \
 && rm -rf /var/lib/apt/lists/*
