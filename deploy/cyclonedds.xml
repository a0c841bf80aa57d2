<?xml version="1.0" encoding="UTF-8"?>
<!--
  swarm's default Cyclone DDS configuration: everything stays on this machine.
  * bound to the loopback interface only; multicast is off, so discovery uses unicast peers;
  * ParticipantIndex=auto with room for 250 processes per domain (DomainGain widened so that
    indices above 120 do not run into the next domain's ports);
  * a participant lease of 5 s: a killed or paused process is noticed within it (the group
    protocol has its own, shorter heartbeats); shorter leases make discovery of many processes
    on 2 cores much slower (SPDP and liveliness traffic).
  * a heartbeat interval of 1 s instead of Cyclone's 100 ms: while processes keep appearing, every
    reliable (discovery) writer has unacknowledged data and heartbeats every matched reader, one
    unicast datagram each, which answers with an ACKNACK: about 2 N^2 datagrams per interval for
    N processes. Measured with swarm-bench-raw mesh (N processes started at once, each waiting for
    every other's sample; README "Performance"): 48 processes 12.9 s, 18.6 CPU-s, 700 k datagrams
    at 100 ms; 5.6 s, 7.2 CPU-s, 100 k datagrams at 1 s. 64 processes: not ready within 40 s at
    100 ms; 11.6 s at 1 s. Writers still piggyback heartbeats on data, so steady traffic is acked
    at once; only the repair of a lost packet (none seen on loopback) can wait up to 1 s.
    `swarm run` replaces it with one sized to the run (100 ms up to 20 processes, then growing
    with the square of the run; dds::heartbeat_ms_for_processes): 1 s costs a 16-agent run 2-3 s
    of start-up, because a discovery packet that arrives before its sender is known waits for it.
  * samples above 1 MiB serialised are dropped by Cyclone (Internal/MaxSampleSize).
  Every swarm process and test loads this file unless the dds-config option or CYCLONEDDS_URI says otherwise.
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
    <Internal>
      <HeartbeatInterval>1s</HeartbeatInterval>
      <!-- Samples whose serialised size is above this are dropped by Cyclone itself, in either
           direction (a 16 MiB string never reaches a reader's cache). swarm's largest sample is an
           event of at most 64 KiB of detail (the ingress checks, docs/SECURITY.md). -->
      <MaxSampleSize>1MiB</MaxSampleSize>
    </Internal>
    <Tracing>
      <Verbosity>warning</Verbosity>
    </Tracing>
  </Domain>
</CycloneDDS>
