# The whole system on one internal compose network (nothing in it reaches any
# other address), and a GCS client that plans the orchard mission through it
# (with the RRT* comparison) and exits with the client's exit code:
#   deploy/docker/base-image
#   docker-compose -f deploy/docker/compose.yaml up --build --abort-on-container-exit --exit-code-from gcs
# Docker drops multicast on internal networks, so discovery goes through two
# uavplan-discovery-servers (a primary and a backup), found by service name.
# More planners: --scale planner=N (and UAVPLAN_PLANNERS=N for the client to wait for).
version: "2.4"

x-uavplan: &uavplan
  image: uavplan
  build:
    context: ../..
    dockerfile: deploy/docker/Dockerfile
  environment:
    UAVPLAN_DOMAIN: "42"
    UAVPLAN_DISCOVERY_SERVERS: "discovery-1 discovery-2"
  networks: [gcs]
  init: true
  dns_opt: ["timeout:1", "attempts:1"]

services:
  discovery-1:
    <<: *uavplan
    command: ["uavplan-discovery-server", "--name", "discovery-1", "--server-id", "0"]
  discovery-2:
    <<: *uavplan
    command: ["uavplan-discovery-server", "--name", "discovery-2", "--server-id", "1"]
  world-model:
    <<: *uavplan
    command: ["uavplan-world-model", "--name", "world-model", "--world", "examples/orchard.yaml"]
  estimator:
    <<: *uavplan
    command: ["uavplan-energy-estimator", "--name", "estimator", "--state", "/state/default-planner"]
    volumes: ["state:/state"]
  comparator:
    <<: *uavplan
    command: ["uavplan-comparator", "--name", "comparator"]
  # One service, scaled: each replica is named after its container.
  planner:
    <<: *uavplan
    scale: 2
    command: ["uavplan-planner", "--islands", "2"]
  gcs:
    <<: *uavplan
    environment:
      UAVPLAN_DOMAIN: "42"
      UAVPLAN_DISCOVERY_SERVERS: "discovery-1 discovery-2"
      UAVPLAN_PLANNERS: "${UAVPLAN_PLANNERS:-2}"
    depends_on: [discovery-1, discovery-2, world-model, estimator, comparator, planner]
    volumes: ["../../out/compose:/out"]
    entrypoint: ["/bin/sh", "-c"]
    # The entrypoint script renders the profile for each of the two commands.
    command:
      - >-
        /opt/uavplan/deploy/docker/entrypoint uavplan status --wait-planners "$$UAVPLAN_PLANNERS" --wait 60 &&
        /opt/uavplan/deploy/docker/entrypoint uavplan plan examples/orchard.yaml --via dds --compare --out /out

networks:
  gcs:
    internal: true

volumes:
  state:
