<?xml version="1.0" encoding="utf-8"?>
<!-- Cyclone DDS 0.10.2 config template for several hosts with unicast discovery
     (shared/notes/cyclonedds-0.10.md 3b). Render it with launch_scripts/make_cyclonedds_xml.sh:
     The IFACE placeholder becomes name="eth0" or address="10.0.0.1" (this host's interface), the
     PEERS placeholder one Peer line per other host plus this host's own address (without it, processes
     on the same host do not find each other when multicast is off). ParticipantIndex auto is
     required when multicast is off (notes 3b). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces><NetworkInterface @IFACE@/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>50</MaxAutoParticipantIndex>
      <Peers>
@PEERS@
      </Peers>
      <LeaseDuration>1 s</LeaseDuration>
    </Discovery>
  </Domain>
</CycloneDDS>
