# A robot's identity (robot2): fuzzynav-sim run --link dds --robot-id robot2 --no-goal --dds-config THIS
# (a robot identity may not publish goals: an operator sets them, see operator.yaml).
dds:
  backend: fastdds               # fastdds | cyclonedds (--backend overrides)
  domain_id: 0
  fastdds_profiles: ../qos/fastdds_profiles.xml
  cyclonedds_config: ../qos/cyclonedds.xml
  topic_prefix: fuzzynav         # the permissions name fuzzynav/* topics
  security:
    enabled: true
    identity_ca: ../../build/pki/identity_ca.pem
    identity_certificate: ../../build/pki/robot2/cert.pem
    private_key: ../../build/pki/robot2/key.pem
    permissions_ca: ../../build/pki/permissions_ca.pem
    governance: ../../build/pki/governance.p7s
    permissions: ../../build/pki/robot2/permissions.p7s
