# The identity of an operator bound to robot2 only (make-dev-pki.sh FUZZYNAV_OPERATORS:
# operator2 is bound to the last robot): fuzzynav-ctl --config THIS goal robot2 10 0.
# Its permissions grant partition robot2 alone, so robots: [robot1] would fail to start;
# see operator.yaml for the keys.
dds:
  backend: fastdds               # fastdds | cyclonedds (--backend overrides)
  domain_id: 0
  fastdds_profiles: ../qos/fastdds_profiles.xml
  cyclonedds_config: ../qos/cyclonedds.xml
  topic_prefix: fuzzynav
  security:
    enabled: true
    identity_ca: ../../build/pki/identity_ca.pem
    identity_certificate: ../../build/pki/operator2/cert.pem
    private_key: ../../build/pki/operator2/key.pem
    permissions_ca: ../../build/pki/permissions_ca.pem
    governance: ../../build/pki/governance.p7s
    permissions: ../../build/pki/operator2/permissions.p7s
    robots: [robot2]
