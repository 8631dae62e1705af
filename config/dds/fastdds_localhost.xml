<?xml version="1.0" encoding="UTF-8" ?>
<!-- Fast DDS profile for the cell. Set FASTRTPS_DEFAULT_PROFILES_FILE to this file in every
     process (the bringup, the launch file, the tests and the demo do), next to
     ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST.
     * A 16 MiB shared-memory segment: 640x480 images fit (~3 ms, lossless).
     * UDPv4 only on loopback: the whitelist limits the interfaces the transport sends on and binds
       its receive sockets to; discovery listens on 127.0.0.1 (metatraffic locator) and finds its
       peers through 127.0.0.1 (initial peers), no multicast group is joined. The user-data
       locators are left to Fast DDS (naming a UDP one would drop the shared-memory locator:
       images then go over UDP and half of them were lost). What
       Fast DDS still opens elsewhere is in docs/reliability.md ("DDS sockets").
     * A 2 s participant lease, announced every 0.25 s: a killed node's services disappear from
       its peers within about 2 s (the default lease is 20 s), so a caller answers UNAVAILABLE
       instead of waiting for its deadline. A 1 s lease was missed by live nodes on the loaded
       2-core machine (a peer vanished for a moment and the answer in flight was lost). -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>shm_big</transport_id>
      <type>SHM</type>
      <segment_size>16777216</segment_size>
      <maxMessageSize>16777216</maxMessageSize>
    </transport_descriptor>
    <transport_descriptor>
      <transport_id>udp_loopback</transport_id>
      <type>UDPv4</type>
      <interfaceWhiteList>
        <address>127.0.0.1</address>
      </interfaceWhiteList>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="grasp_nodes_participant" is_default_profile="true">
    <rtps>
      <builtin>
        <discovery_config>
          <leaseDuration>
            <sec>2</sec>
          </leaseDuration>
          <leaseAnnouncement>
            <sec>0</sec>
            <nanosec>250000000</nanosec>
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
      <userTransports>
        <transport_id>shm_big</transport_id>
        <transport_id>udp_loopback</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
</profiles>
