<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS on this machine only: the loopback interface, no multicast, discovery by
     unicast to 127.0.0.1 (participant indices 0..MaxAutoParticipantIndex on that address).
     Tandem's default when CYCLONEDDS_URI is not set; tests use it too. Any domain id (each
     test picks its own so parallel tests do not see each other). A Fast DDS participant
     joins by UDPv4 on 127.0.0.1 with 127.0.0.1 as its initial peer (docs/distribution.md). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
