<?xml version="1.0" encoding="utf-8"?>
<!-- Cyclone DDS 0.10.2 fragment for DDS domain ids 233..252, which the default port mapping
     (7400 + 250 d) cannot hold (ports above 65535). Append it to the main config:
       CYCLONEDDS_URI=file://<repo>/config/cyclonedds/loopback.xml,file://<repo>/config/cyclonedds/high_domains.xml
     Base 2270 puts domain d at 2270 + 250 d = 7400 + 250 (d - 21) + 120: inside the unused gap
     between the ports of default-mapped domains d - 21 and d - 20 (each uses offsets 0..111 with
     MaxAutoParticipantIndex 50), so runs on high domains and on default-mapped ones do not collide.
     Every process of a run must use it. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <Discovery>
      <Ports><Base>2270</Base></Ports>
    </Discovery>
  </Domain>
</CycloneDDS>
