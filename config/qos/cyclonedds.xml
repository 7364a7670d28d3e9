<?xml version="1.0" encoding="UTF-8" ?>
<!-- fuzzynav configuration for Cyclone DDS: the one place where the Cyclone backend's
     network settings and QoS are set (the code only looks endpoints up by topic).

     Cyclone DDS 0.10 (Debian 12) has no QoS profiles in its XML, so this file holds two parts:
     - <CycloneDDS>: Cyclone's own configuration, handed verbatim to dds_create_domain();
     - <qos>: one <writer>/<reader> per topic, read by server/cyclonedds/cyclone_config.cpp
       (unknown elements or attributes are errors with file:line).
     The QoS equals config/qos/fastdds_profiles.xml endpoint for endpoint (tests/interop checks
     it), so every Fast DDS/Cyclone pairing matches. Times are in seconds; a missing deadline or
     lease means infinite. Offered deadline/lease (writer) <= requested (reader): the DDS rule. -->
<fuzzynav_cyclonedds>
  <CycloneDDS xmlns="https://cdds.io/config">
    <!-- "any": the same settings for whatever dds.domain_id is configured -->
    <Domain id="any">
      <General>
        <!-- loopback has no multicast: discovery is unicast to the peers below -->
        <Interfaces>
          <NetworkInterface address="127.0.0.1"/>
        </Interfaces>
        <AllowMulticast>false</AllowMulticast>
        <!-- 16 kB sonar scans and 17 kB planner_debug samples go out as one datagram, as Fast
             DDS sends them -->
        <MaxMessageSize>65500B</MaxMessageSize>
      </General>
      <Discovery>
        <ParticipantIndex>auto</ParticipantIndex>
        <!-- peers are probed at participant indices 0..31: Fast DDS' maxInitialPeersRange -->
        <MaxAutoParticipantIndex>31</MaxAutoParticipantIndex>
        <Peers>
          <Peer address="127.0.0.1"/>
        </Peers>
        <!-- as Fast DDS' leaseDuration / leaseAnnouncement -->
        <LeaseDuration>10s</LeaseDuration>
        <SPDPInterval>1s</SPDPInterval>
      </Discovery>
      <Internal>
        <!-- as the Fast DDS cmd_writer heartbeatPeriod: a lost command is repaired quickly -->
        <HeartbeatInterval>50ms</HeartbeatInterval>
      </Internal>
      <Tracing>
        <!-- stderr, i.e. the journal under systemd: never a cyclonedds.log in the cwd -->
        <Verbosity>warning</Verbosity>
        <OutputFile>stderr</OutputFile>
      </Tracing>
    </Domain>
  </CycloneDDS>

  <qos>
    <!-- robot -> service: newest sample only -->
    <writer topic="sonar" reliability="best_effort" durability="volatile" history_depth="1"
            deadline_s="0.25" liveliness="automatic" lease_s="2"/>
    <reader topic="sonar" reliability="best_effort" durability="volatile" history_depth="1"
            deadline_s="0.5" liveliness="automatic" lease_s="3"/>
    <writer topic="pose" reliability="best_effort" durability="volatile" history_depth="1"
            deadline_s="0.25" liveliness="automatic" lease_s="2"/>
    <reader topic="pose" reliability="best_effort" durability="volatile" history_depth="1"
            deadline_s="0.5" liveliness="automatic" lease_s="3"/>

    <!-- operator -> service: a late-joining daemon still gets the current goal -->
    <writer topic="goal" reliability="reliable" durability="transient_local" history_depth="1"/>
    <reader topic="goal" reliability="reliable" durability="transient_local" history_depth="1"/>

    <!-- service -> robot: reliable so a final stop is not lost; keep last 1 per robot -->
    <writer topic="cmd" reliability="reliable" max_blocking_s="0.001" durability="volatile"
            history_depth="1" deadline_s="0.25"/>
    <reader topic="cmd" reliability="reliable" durability="volatile" history_depth="1"
            deadline_s="0.5"/>

    <!-- service -> robot with a hot standby (dds.ownership_strength > 0): as the Fast DDS
         cmd_exclusive_writer/_reader; the daemon sets its strength -->
    <writer topic="cmd" ownership="exclusive" reliability="reliable" max_blocking_s="0.001"
            durability="volatile" history_depth="1" deadline_s="0.075"
            liveliness="manual_by_topic" lease_s="0.075"/>
    <reader topic="cmd" ownership="exclusive" reliability="reliable" durability="volatile"
            history_depth="1" deadline_s="0.075" liveliness="manual_by_topic" lease_s="0.075"/>

    <!-- service -> operators -->
    <writer topic="status" reliability="reliable" max_blocking_s="0.001" durability="volatile"
            history_depth="1"/>
    <reader topic="status" reliability="reliable" durability="volatile" history_depth="1"/>

    <!-- service -> viewers: the planner's internals at a low rate; a lost one is replaced by
         the next. A viewer reads the other topics with their readers above. -->
    <writer topic="planner_debug" reliability="best_effort" durability="volatile"
            history_depth="1"/>
    <reader topic="planner_debug" reliability="best_effort" durability="volatile"
            history_depth="1"/>
  </qos>
</fuzzynav_cyclonedds>
