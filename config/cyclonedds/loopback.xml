<?xml version="1.0" encoding="utf-8"?>
<!-- Cyclone DDS 0.10.2 config for all processes on one host (shared/notes/cyclonedds-0.10.md 3a).
     Unicast discovery over lo: lo is not multicast-capable. ParticipantIndex auto with a high
     MaxAutoParticipantIndex allows many processes per domain (the default of 9 is too few);
     the Peer without a port expands to the unicast discovery ports of indices 0..Max.
     LeaseDuration 1 s: a process that dies without deleting its participant is dropped by its
     peers after about 1 s instead of 10 s (notes section 6). Use: CYCLONEDDS_URI=file://<this file>
     SocketReceiveBufferSize max 4MiB: every UDP socket asks the kernel for 4 MiB (Linux doubles it: 8 MiB;
     capped at net.core.rmem_max). A loopback datagram costs ~1.3 KB of it, so 8 MiB hold ~6500: 0.33 s of
     the shaper's 20 000 datagrams/s at 10 kHz (Cyclone's default asks for 1 MiB: 82 ms). min default: a
     host with a lower rmem_max still runs; run.sh / start_process.sh warn then, and every process logs
     the buffers its sockets got (README "UDP receive buffers"). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces><NetworkInterface name="lo"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>50</MaxAutoParticipantIndex>
      <Peers><Peer Address="127.0.0.1"/></Peers>
      <LeaseDuration>1 s</LeaseDuration>
    </Discovery>
    <Internal>
      <SocketReceiveBufferSize min="default" max="4MiB"/>
    </Internal>
  </Domain>
</CycloneDDS>
