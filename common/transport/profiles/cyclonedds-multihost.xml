<?xml version="1.0" encoding="UTF-8"?>
<!--
  quadsearch: Cyclone DDS 0.10 across hosts (one learner host, several actor hosts), unicast only.
  Built into the binaries as transport.profile "multihost". Per host, set
    QS_DDS_INTERFACE   the interface that reaches the other hosts (default eth0)
    QS_DDS_LEARNER_HOST the learner's host name or address (default localhost: the learner itself)
  and list every other host in transport.peers (comma-separated) so that monitors and actors
  discover each other too. Step by step: docs/transport.md.
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="${QS_DDS_INTERFACE:-eth0}" multicast="false"/>
      </Interfaces>
      <!-- Multicast is often filtered between hosts (and absent between network namespaces):
           discovery and data are unicast. -->
      <AllowMulticast>false</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
      <!-- Retransmit in large datagrams too: with the 1456 B default, recovering a burst the
           socket buffer dropped takes a thousand round trips (5 MB/s instead of 500+ MB/s when
           net.core.rmem_max is at the kernel default; docs/transport.md). -->
      <MaxRexmitMessageSize>65500B</MaxRexmitMessageSize>
    </General>
    <Discovery>
      <!-- Unicast discovery probes the participant-index ports of every peer: 119 is the most
           the default port mapping allows per domain (10 + 2 * 119 + 1 < 250), i.e. room for
           120 processes per host and domain. -->
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>119</MaxAutoParticipantIndex>
      <Peers>
        <Peer Address="${QS_DDS_LEARNER_HOST:-localhost}"/>
      </Peers>
    </Discovery>
    <Internal>
      <SocketReceiveBufferSize min="default" max="8MB"/>
      <SocketSendBufferSize min="default" max="8MB"/>
      <Watermarks>
        <WhcHigh>32MB</WhcHigh>
      </Watermarks>
    </Internal>
  </Domain>
</CycloneDDS>
