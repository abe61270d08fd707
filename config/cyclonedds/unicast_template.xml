<?xml version="1.0" encoding="utf-8"?>
<!-- Cyclone DDS 0.10.2 config template for several hosts with unicast discovery
     (shared/notes/cyclonedds-0.10.md 3b). Render it with launch_scripts/make_cyclonedds_xml.sh:
     @IFACE@ is the interface name or address of this host, @PEERS@ one <Peer Address="..."/>
     per other host. ParticipantIndex auto is required when multicast is off. -->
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
