# handforge for cluster jobs (docs/distributed.md): Debian 12 with the project's packages, built from
# this checkout. Build from the repository root:
#   docker build -f scripts/distributed/Dockerfile -t handforge:0.1 .
FROM debian:12
COPY . /opt/handforge
WORKDIR /opt/handforge
RUN scripts/install-deps.sh && scripts/build.sh release && rm -rf /var/lib/apt/lists/*
ENV PATH=/opt/handforge/build/release:$PATH
