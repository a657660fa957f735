<?xml version="1.0" encoding="UTF-8"?>
<!-- Two machines on one wired network, e.g. the real-time control PC (192.168.10.2) and the
     tracking PC (192.168.10.3): copy this file to both, set the interface to the machine's own
     address and list the other one as a peer, then export
     CYCLONEDDS_URI=file:///path/to/two-machines.xml before `tandem node ...` or `tandem run
     --dds`. Unicast discovery (no multicast needed on the switch); a ROS 2 Humble machine on
     the same network joins with RMW_IMPLEMENTATION=rmw_cyclonedds_cpp and the same file
     (listing all peers), or with Fast DDS and these addresses as its initial peers.
     Not tested here (one machine): docs/distribution.md. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="192.168.10.2"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="192.168.10.2"/>
        <Peer address="192.168.10.3"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
