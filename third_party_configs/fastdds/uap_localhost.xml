<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS profile of the UAP closed-loop processes (packages/uap_dds): localhost only.
  - builtin transports off; user transports: shared memory, and UDPv4 whitelisted to 127.0.0.1;
  - no multicast: discovery is unicast to 127.0.0.1 (initial peers without a port = the well-known
    ports of participant ids 0..3 of the domain; each node sets its own fixed participant id: sim 0,
    prediction 1, planner 2) and the participant listens for discovery on one 127.0.0.1 unicast
    locator; user data goes over shared memory between local processes (UDP on 127.0.0.1 otherwise);
  - the shared-memory segment is raised to 4 MiB (default 512 KiB): an ensemble PredictionSet of
    20 obstacles x 5 members x 3 modes x 30 steps is ~ 0.45 MB;
  - participant lease 3 s (default 20 s), so a killed peer is noticed within seconds.
  The domain id is not set here: the nodes take it from UAP_DDS_DOMAIN (then ROS_DOMAIN_ID, else 0).
  uap_dds refuses to start a participant whose QoS is not localhost-only (uap::dds::localhost_problem).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>uap_shm</transport_id>
        <type>SHM</type>
        <segment_size>4194304</segment_size>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>uap_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="uap_localhost">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>uap_shm</transport_id>
          <transport_id>uap_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration>
              <sec>3</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>1</sec>
            </leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
