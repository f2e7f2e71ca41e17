# One image for every uavplan service and the GCS client, built from this
# checkout with Debian 12's packages only (scripts/install-deps).
#   docker build -f deploy/docker/Dockerfile -t uavplan .
FROM debian:bookworm
ENV DEBIAN_FRONTEND=noninteractive
WORKDIR /opt/uavplan
COPY . .
RUN scripts/install-deps && rm -rf build && scripts/build && rm -rf /var/lib/apt/lists/*
ENV PATH=/opt/uavplan/build/bin:$PATH
ENTRYPOINT ["/opt/uavplan/deploy/docker/entrypoint"]
