# The uavplan services and GCS client, built from this checkout with Debian
# 12's packages only. Two stages: `build` compiles (toolchain, JDK for
# fastddsgen, -dev packages); the runtime image gets the programs and their
# shared libraries, no compiler and no JDK.
#
# BASE is a local image: deploy/docker/base-image makes it with debootstrap
# and `docker import`, so no build ever asks a registry.
#   deploy/docker/base-image && docker build -f deploy/docker/Dockerfile -t uavplan .
ARG BASE=uavplan-base:bookworm

FROM ${BASE} AS build
ENV DEBIAN_FRONTEND=noninteractive
WORKDIR /src
# The package layer first, apart from the source: a source change rebuilds
# only the layers below it.
COPY scripts/install-deps scripts/install-deps
RUN scripts/install-deps --build && rm -rf /var/lib/apt/lists/*
# What the programs are built from, and nothing else: a change to deploy/,
# the docs or the tests does not rebuild them.
COPY CMakeLists.txt ./
COPY cmake cmake
COPY idl idl
COPY core core
COPY services services
COPY apps apps
RUN rm -rf build \
 && cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DUAVPLAN_BUILD_TESTS=OFF -DUAVPLAN_BUILD_BENCH=OFF \
 && cmake --build build --parallel "$(nproc)" \
      --target uavplan uavplan-world-model uavplan-planner uavplan-energy-estimator uavplan-comparator \
        uavplan-discovery-server

FROM ${BASE} AS runtime
ENV DEBIAN_FRONTEND=noninteractive
COPY deploy/docker/runtime-packages /tmp/runtime-packages
# Shared libraries only: no documentation, manuals or translations (the
# licences stay), and no package archives or lists left behind.
RUN printf '%s\n' 'path-exclude=/usr/share/doc/*' 'path-include=/usr/share/doc/*/copyright' \
      'path-exclude=/usr/share/man/*' 'path-exclude=/usr/share/locale/*' >/etc/dpkg/dpkg.cfg.d/01-uavplan-slim \
 && apt-get update -qq \
 && xargs -a /tmp/runtime-packages apt-get install -y -qq --no-install-recommends >/dev/null \
 && apt-get clean && rm -rf /var/lib/apt/lists/* /tmp/runtime-packages
# The estimator's state directory, for the unprivileged user of
# compose.secure.yaml (a new named volume takes its owner over).
RUN install -d -o 10001 -g 10001 -m 700 /state
WORKDIR /opt/uavplan
COPY --from=build /src/build/bin/ build/bin/
COPY examples examples
COPY deploy deploy
ENV PATH=/opt/uavplan/build/bin:$PATH
ENTRYPOINT ["/opt/uavplan/deploy/docker/entrypoint"]
