# fuzzynavd with DDS Security, in place in the source tree: first run
#   deploy/pki/make-dev-pki.sh          (writes build/pki: CAs, identities, signed documents)
#   fuzzynavd --config config/security/fuzzynavd-secure.yaml
# Relative paths are relative to this file's folder. Only the dds section differs from
# config/fuzzynavd.yaml (every other key keeps its default).
planner:
  config: ../planner.yaml
dds:
  backend: fastdds               # fastdds | cyclonedds (--backend overrides)
  domain_id: 0
  fastdds_profiles: ../qos/fastdds_profiles.xml
  cyclonedds_config: ../qos/cyclonedds.xml
  topic_prefix: fuzzynav         # the permissions name fuzzynav/* topics
  participant_name: fuzzynavd
  security:
    enabled: true
    identity_ca: ../../build/pki/identity_ca.pem
    identity_certificate: ../../build/pki/fuzzynavd/cert.pem
    private_key: ../../build/pki/fuzzynavd/key.pem
    permissions_ca: ../../build/pki/permissions_ca.pem
    governance: ../../build/pki/governance.p7s
    permissions: ../../build/pki/fuzzynavd/permissions.p7s
    # Per-robot binding (default on): each listed robot's sonar, pose, commands, goals and
    # status travel in the DDS partition named after it, which only that robot's identity and
    # the operators bound to it may use (operator.yaml); samples or goals a robot's partition
    # carries under another robot id are refused (counted: "identity mismatches" in the status
    # line, and logged). Robots not listed are not served. planner_debug stays in the default
    # partition. false: topic-level permissions only (make-dev-pki.sh with
    # FUZZYNAV_BIND_ROBOTS=0).
    bind_robots: true
    robots: [robot1, robot2]
