<?xml version="1.0" encoding="UTF-8"?>
<!--
  swarm's default Cyclone DDS configuration: everything stays on this machine.
  * bound to the loopback interface only; multicast is off, so discovery uses unicast peers;
  * ParticipantIndex=auto with room for 250 processes per domain (DomainGain widened so that
    indices above 120 do not run into the next domain's ports);
  * a participant lease of 5 s: a killed or paused process is noticed within it (the group
    protocol has its own, shorter heartbeats); shorter leases make discovery of many processes
    on 2 cores much slower (SPDP and liveliness traffic).
  Every swarm process and test loads this file unless --dds-config or CYCLONEDDS_URI says otherwise.
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo" />
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <DontRoute>true</DontRoute>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>250</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1" />
      </Peers>
      <Ports>
        <DomainGain>1000</DomainGain>
      </Ports>
      <LeaseDuration>5s</LeaseDuration>
    </Discovery>
    <Tracing>
      <Verbosity>warning</Verbosity>
    </Tracing>
  </Domain>
</CycloneDDS>
