<?xml version="1.0" encoding="UTF-8"?>
<!--
  A Fast DDS 2.9 profile for joining a swarm run from outside (docs/INTEROP.md): the Fast DDS
  counterpart of deploy/cyclonedds.xml.
  * UDPv4 only, bound to the loopback interface only: the builtin transports (shared memory and
    the default UDP on every interface) are off, the one UDPv4 transport has interfaceWhiteList
    127.0.0.1 (Fast DDS 2.9's binding to an interface), and every unicast locator is 127.0.0.1;
    there is no multicast locator. Checked with the interop reader: `ss -uanp` lists its three
    sockets on 127.0.0.1 only, and /proc/net/igmp shows no multicast group joined.
  * The same well-known ports as swarm's Cyclone config: DomainGain 1000 (Fast DDS's default is
    250; Cyclone's config widens it so that 250 participant indices fit in one domain), so domain
    D, participant index i listen on 7400 + 1000 D + 10 + 2 i (discovery) and + 11 + 2 i (data).
  * No multicast (swarm turns it off; loopback has none): discovery is unicast. The initial peers
    are 127.0.0.1 on the discovery ports of indices 0..250 (maxInitialPeersRange 251), every index
    swarm's processes may take (MaxAutoParticipantIndex 250 in deploy/cyclonedds.xml).
  * participantID 0: inside the range of indices that Cyclone probes and announces itself to.
    When the port is taken (a run is going, or another observer has it), Fast DDS moves on to the
    next free one, as Cyclone's processes do, so any number of observers can use this file. An
    observer started before a run is announced to by every process of the run as it starts and
    sees the run from its first sample (measured: 0 of 2,974 samples missing). With an index
    outside Cyclone's range (251 and up, say) a process learns of the observer only from the
    observer's next announcement, and the observer misses the first steps of a run that starts
    within that time (measured with announcements every 0.25 s: 24 of 2,970 samples missing).
  * Announcements every 1 s (Fast DDS's default is 3 s), after a burst of 5 at 0.1 s.
  * A socket receive buffer of 4 MB (as far as net.core.rmem_max allows) instead of Linux's
    208 KB: a reader that falls behind for a few tenths of a second in a busy run must not lose
    datagrams, because the topics with KEEP_LAST history (docs/INTEROP.md) no longer hold them
    when the repair is asked for (seen once here with the default: 387 samples of a run lost).
  * The participant lease is 5 s, as swarm's.
  * Readers and writers allocate each sample's buffer at its size (DYNAMIC_REUSABLE): Fast DDS's
    default sizes it at the type's largest serialized size, which is megabytes for GroupEstimate
    (its targets are bounded by the largest swarm, 100,000 agents).
  Use: DomainParticipantFactory::get_instance()->load_XML_profiles_file("deploy/fastdds.xml"),
  then create_participant_with_profile(domain, "swarm_participant"), or export
  FASTRTPS_DEFAULT_PROFILES_FILE=deploy/fastdds.xml (the profiles below are the defaults).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>swarm_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <maxInitialPeersRange>251</maxInitialPeersRange>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="swarm_participant" is_default_profile="true">
      <rtps>
        <name>swarm-observer</name>
        <participantID>0</participantID>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>swarm_udp_loopback</transport_id>
        </userTransports>
        <port>
          <portBase>7400</portBase>
          <domainIDGain>1000</domainIDGain>
          <participantIDGain>2</participantIDGain>
          <offsetd0>0</offsetd0>
          <offsetd1>10</offsetd1>
          <offsetd2>1</offsetd2>
          <offsetd3>11</offsetd3>
        </port>
        <defaultUnicastLocatorList>
          <locator>
            <udpv4>
              <address>127.0.0.1</address>
            </udpv4>
          </locator>
        </defaultUnicastLocatorList>
        <builtin>
          <discovery_config>
            <leaseDuration>
              <sec>5</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>1</sec>
            </leaseAnnouncement>
            <initialAnnouncements>
              <count>5</count>
              <period>
                <sec>0</sec>
                <nanosec>100000000</nanosec>
              </period>
            </initialAnnouncements>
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

    <data_writer profile_name="swarm_writer" is_default_profile="true">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_writer>

    <data_reader profile_name="swarm_reader" is_default_profile="true">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_reader>
  </profiles>
</dds>
