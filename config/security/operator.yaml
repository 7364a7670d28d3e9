# The operator's identity: fuzzynav-ctl --config THIS goal robot1 10 0 | status --watch
dds:
  backend: fastdds               # fastdds | cyclonedds (--backend overrides)
  domain_id: 0
  fastdds_profiles: ../qos/fastdds_profiles.xml
  cyclonedds_config: ../qos/cyclonedds.xml
  topic_prefix: fuzzynav         # the permissions name fuzzynav/* topics
  security:
    enabled: true
    identity_ca: ../../build/pki/identity_ca.pem
    identity_certificate: ../../build/pki/operator/cert.pem
    private_key: ../../build/pki/operator/key.pem
    permissions_ca: ../../build/pki/permissions_ca.pem
    governance: ../../build/pki/governance.p7s
    permissions: ../../build/pki/operator/permissions.p7s
