# The whole system on one compose network, and a GCS client that plans the
# orchard mission through it (with the RRT* comparison) and exits with the
# client's exit code:
#   docker-compose -f deploy/docker/compose.yaml up --build --abort-on-container-exit --exit-code-from gcs
# The network is internal: nothing in it reaches any other address.
version: "3.8"

x-uavplan: &uavplan
  image: uavplan
  build:
    context: ../..
    dockerfile: deploy/docker/Dockerfile
  environment:
    UAVPLAN_DOMAIN: "42"
  networks: [gcs]
  init: true

services:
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
  planner-1:
    <<: *uavplan
    command: ["uavplan-planner", "--name", "planner-1", "--islands", "2"]
  planner-2:
    <<: *uavplan
    command: ["uavplan-planner", "--name", "planner-2", "--islands", "2"]
  gcs:
    <<: *uavplan
    depends_on: [world-model, estimator, comparator, planner-1, planner-2]
    volumes: ["../../out/compose:/out"]
    entrypoint: ["/bin/sh", "-c"]
    # The entrypoint script renders the profile for each of the two commands.
    command:
      - >-
        /opt/uavplan/deploy/docker/entrypoint uavplan status --wait-planners 2 --wait 30 &&
        /opt/uavplan/deploy/docker/entrypoint uavplan plan examples/orchard.yaml --via dds --compare
        --param init_line=0.1 --param vrand_decay=1 --out /out

networks:
  gcs:
    internal: true

volumes:
  state:
