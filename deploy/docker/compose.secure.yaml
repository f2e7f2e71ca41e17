# DDS Security on the compose network: every container authenticates with
# its own identity, may write only what its role's permissions grant, and
# every topic is encrypted. First make the files (once; keep ca.key offline):
#   deploy/security/make-security out/security gcs:gcs world-model:world-model estimator:estimator \
#     comparator:comparator planner:planner
# then add this file to the command:
#   docker-compose -f deploy/docker/compose.yaml -f deploy/docker/compose.secure.yaml up --build \
#     --abort-on-container-exit --exit-code-from gcs
# The replicas of `planner` share the planner identity.
#
# Discovery: Fast DDS 2.9's discovery server does not authenticate its
# clients (secure discovery servers came with Fast DDS 2.10), so here every
# participant announces itself by unicast to every container of the system
# (UAVPLAN_PEERS, resolved by service name), and the discovery servers idle.
version: "2.4"

x-secured: &secured
  volumes: ["../../out/security:/security:ro"]

x-idle: &idle
  entrypoint: ["sleep", "infinity"]
  command: []

services:
  discovery-1: *idle
  discovery-2: *idle
  world-model:
    <<: *secured
    environment: &peers
      UAVPLAN_DISCOVERY_SERVERS: ""
      UAVPLAN_PEERS: "world-model estimator comparator planner gcs"
      UAVPLAN_SECURITY_DIR: /security
      UAVPLAN_IDENTITY: world-model
  estimator:
    volumes: ["state:/state", "../../out/security:/security:ro"]
    environment:
      <<: *peers
      UAVPLAN_IDENTITY: estimator
  comparator:
    <<: *secured
    environment:
      <<: *peers
      UAVPLAN_IDENTITY: comparator
  planner:
    <<: *secured
    environment:
      <<: *peers
      UAVPLAN_IDENTITY: planner
  gcs:
    volumes: ["../../out/compose:/out", "../../out/security:/security:ro"]
    environment:
      <<: *peers
      UAVPLAN_IDENTITY: gcs
