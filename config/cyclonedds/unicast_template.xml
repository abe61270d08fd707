<?xml version="1.0" encoding="utf-8"?>
<!-- Cyclone DDS 0.10.2 config template for several hosts with unicast discovery
     (shared/notes/cyclonedds-0.10.md 3b). Render it with launch_scripts/make_cyclonedds_xml.sh:
     The IFACE placeholder becomes name="eth0" or address="10.0.0.1" (this host's interface), the
     PEERS placeholder one Peer line per other host plus this host's own address (without it, processes
     on the same host do not find each other when multicast is off). ParticipantIndex auto is
     required when multicast is off (notes 3b).
     SocketReceiveBufferSize max 4MiB: every UDP socket asks the kernel for 4 MiB (Linux doubles it: 8 MiB;
     capped at net.core.rmem_max). A loopback datagram costs ~1.3 KB of it, so 8 MiB hold ~6500: 0.33 s of
     the shaper's 20 000 datagrams/s at 10 kHz (Cyclone's default asks for 1 MiB: 82 ms). min default: a
     host with a lower rmem_max still runs; run.sh / start_process.sh warn then, and every process logs
     the buffers its sockets got (README "UDP receive buffers"). -->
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
    <Internal>
      <SocketReceiveBufferSize min="default" max="4MiB"/>
    </Internal>
  </Domain>
</CycloneDDS>
