# DDS Security on the compose network: every container authenticates with
# its own identity, may write only what its role's permissions grant, and
# every topic is encrypted. First make the files (once; out/security/ca, the
# CA and its key, stays on this machine and is never mounted):
#   deploy/security/make-security --owner 10001:10001 out/security gcs:gcs world-model:world-model \
#     estimator:estimator comparator:comparator planner:planner
#   install -d -o 10001 -g 10001 out/compose
# then add this file to the command:
#   docker-compose -f deploy/docker/compose.yaml -f deploy/docker/compose.secure.yaml up --build \
#     --abort-on-container-exit --exit-code-from gcs
# The replicas of `planner` share the planner identity.
#
# Least privilege: each container mounts its own bundle (out/security/NAME:
# its certificate, key and permissions, the CA certificate and the governance)
# and nothing else of out/security; it runs as user 10001 (UAVPLAN_USER
# overrides it: the bundles, key.pem included, must be readable by that user,
# and out/compose writable for gcs; --owner above does the first), with a
# read-only root file system, a tmpfs /tmp (the rendered profile), no
# capabilities and no privilege gain.
#
# Discovery: Fast DDS 2.9's discovery server does not authenticate its
# clients (secure discovery servers came with Fast DDS 2.10), so here every
# participant announces itself by unicast to every container of the system
# (UAVPLAN_PEERS, resolved by service name), and the discovery servers idle.
version: "2.4"

x-confined: &confined
  user: "${UAVPLAN_USER:-10001:10001}"
  read_only: true
  tmpfs: ["/tmp"]
  cap_drop: [ALL]
  security_opt: ["no-new-privileges:true"]

x-idle: &idle
  <<: *confined
  entrypoint: ["sleep", "infinity"]
  command: []

services:
  discovery-1: *idle
  discovery-2: *idle
  world-model:
    <<: *confined
    volumes:
      - ../../out/security/world-model:/security/world-model:ro
      - ../../out/security/world-model/ca.pem:/security/ca.pem:ro
      - ../../out/security/world-model/governance.p7s:/security/governance.p7s:ro
    environment: &peers
      UAVPLAN_DISCOVERY_SERVERS: ""
      UAVPLAN_PEERS: "world-model estimator comparator planner gcs"
      UAVPLAN_SECURITY_DIR: /security
      UAVPLAN_IDENTITY: world-model
  estimator:
    <<: *confined
    # /state: the image makes it for user 10001, and a new volume takes that over.
    volumes:
      - state:/state
      - ../../out/security/estimator:/security/estimator:ro
      - ../../out/security/estimator/ca.pem:/security/ca.pem:ro
      - ../../out/security/estimator/governance.p7s:/security/governance.p7s:ro
    environment:
      <<: *peers
      UAVPLAN_IDENTITY: estimator
  comparator:
    <<: *confined
    volumes:
      - ../../out/security/comparator:/security/comparator:ro
      - ../../out/security/comparator/ca.pem:/security/ca.pem:ro
      - ../../out/security/comparator/governance.p7s:/security/governance.p7s:ro
    environment:
      <<: *peers
      UAVPLAN_IDENTITY: comparator
  planner:
    <<: *confined
    volumes:
      - ../../out/security/planner:/security/planner:ro
      - ../../out/security/planner/ca.pem:/security/ca.pem:ro
      - ../../out/security/planner/governance.p7s:/security/governance.p7s:ro
    environment:
      <<: *peers
      UAVPLAN_IDENTITY: planner
  gcs:
    <<: *confined
    volumes:
      - ../../out/compose:/out
      - ../../out/security/gcs:/security/gcs:ro
      - ../../out/security/gcs/ca.pem:/security/ca.pem:ro
      - ../../out/security/gcs/governance.p7s:/security/governance.p7s:ro
    environment:
      <<: *peers
      UAVPLAN_IDENTITY: gcs
