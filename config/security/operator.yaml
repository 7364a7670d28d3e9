# The operator's identity: fuzzynav-ctl --config THIS goal robot1 10 0 | status --watch
# (also fuzzynav-viz --config THIS: a viewer runs on an operator's identity).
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
    # Per-robot binding (default on, as in the daemon's config): this operator sets goals and
    # reads status only for these robots, each in the DDS partition named after it, which its
    # permissions grant (make-dev-pki.sh FUZZYNAV_OPERATORS; `operator` is bound to every
    # robot). A robot not listed here is refused by fuzzynav-ctl; a robot listed here that the
    # permissions do not grant makes start-up fail. false: the default partition, for
    # permissions made with FUZZYNAV_BIND_ROBOTS=0.
    bind_robots: true
    robots: [robot1, robot2]
