# DDS Security on the compose network: every container authenticates with
# its own identity, may write only what its role's permissions grant, and
# every topic is encrypted. First make the files (once; keep ca.key offline):
#   deploy/security/make-security out/security gcs:gcs world-model:world-model estimator:estimator \
#     comparator:comparator planner:planner discovery-server:discovery-1 discovery-server:discovery-2
# then add this file to the command:
#   docker-compose -f deploy/docker/compose.yaml -f deploy/docker/compose.secure.yaml up --build \
#     --abort-on-container-exit --exit-code-from gcs
# The replicas of `planner` share the planner identity.
version: "2.4"

x-secured: &secured
  volumes: ["../../out/security:/security:ro"]

services:
  discovery-1:
    <<: *secured
    environment: {UAVPLAN_SECURITY_DIR: /security, UAVPLAN_IDENTITY: discovery-1}
  discovery-2:
    <<: *secured
    environment: {UAVPLAN_SECURITY_DIR: /security, UAVPLAN_IDENTITY: discovery-2}
  world-model:
    <<: *secured
    environment: {UAVPLAN_SECURITY_DIR: /security, UAVPLAN_IDENTITY: world-model}
  estimator:
    volumes: ["state:/state", "../../out/security:/security:ro"]
    environment: {UAVPLAN_SECURITY_DIR: /security, UAVPLAN_IDENTITY: estimator}
  comparator:
    <<: *secured
    environment: {UAVPLAN_SECURITY_DIR: /security, UAVPLAN_IDENTITY: comparator}
  planner:
    <<: *secured
    environment: {UAVPLAN_SECURITY_DIR: /security, UAVPLAN_IDENTITY: planner}
  gcs:
    volumes: ["../../out/compose:/out", "../../out/security:/security:ro"]
    environment: {UAVPLAN_SECURITY_DIR: /security, UAVPLAN_IDENTITY: gcs}
