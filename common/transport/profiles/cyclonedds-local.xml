<?xml version="1.0" encoding="UTF-8"?>
<!--
  quadsearch: Cyclone DDS 0.10 for every process on one host, over loopback (qs-train, tests,
  qs-bench transport). Built into the binaries as transport.profile "local"; standard tools use it
  with CYCLONEDDS_URI=file://$PWD/common/transport/profiles/cyclonedds-local.xml. Why each setting: docs/transport.md.
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <!-- Loopback only: nothing leaves the host. Linux's lo has no MULTICAST flag, so discovery
           is unicast to the participant-index ports of 127.0.0.1 (below). -->
      <Interfaces>
        <NetworkInterface address="127.0.0.1" multicast="false"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <!-- Pack fragments of a large sample into (nearly) 64 kB datagrams instead of 14 kB ones. -->
      <MaxMessageSize>65500B</MaxMessageSize>
      <!-- Retransmit in large datagrams too: with the 1456 B default, recovering a burst the
           socket buffer dropped takes a thousand round trips (5 MB/s instead of 500+ MB/s when
           net.core.rmem_max is at the kernel default; docs/transport.md). -->
      <MaxRexmitMessageSize>65500B</MaxRexmitMessageSize>
    </General>
    <Discovery>
      <!-- Each process takes a free index; 7400 + 250 * domain + 10 + 2 * index is its port.
           100 leaves room for a learner, many actors, monitors and tests on one domain. -->
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>100</MaxAutoParticipantIndex>
      <Peers>
        <Peer Address="127.0.0.1"/>
      </Peers>
    </Discovery>
    <Internal>
      <!-- A 1 MB sample arrives as a burst of datagrams: the kernel's socket buffer must hold it.
           Asks for 8 MB and continues with what net.core.rmem_max / wmem_max allow (raise
           those: docs/transport.md). -->
      <SocketReceiveBufferSize min="default" max="8MB"/>
      <SocketSendBufferSize min="default" max="8MB"/>
      <Watermarks>
        <!-- Unacknowledged bytes a reliable writer may have in flight before it blocks. -->
        <WhcHigh>32MB</WhcHigh>
      </Watermarks>
    </Internal>
  </Domain>
</CycloneDDS>
