<?xml version="1.0" encoding="UTF-8"?>
<!-- Loopback-only Cyclone DDS configuration: no multicast, unicast discovery to 127.0.0.1.
     Used by every test and by the demo, so nothing ever reaches a real network. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <!-- Loopback carries 64 kB datagrams: large fragments make images far cheaper to send. -->
      <MaxMessageSize>65000B</MaxMessageSize>
      <FragmentSize>16000B</FragmentSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
    <Internal>
      <!-- Room for a burst of image fragments. Asked for, not required (no min): the kernel grants
           at most net.core.rmem_max, 208 KiB on a stock kernel, and Cyclone then refuses to start
           with a min above it. lookout_container warns once when it gets less. -->
      <SocketReceiveBufferSize max="4MB"/>
      <!-- Samples larger than this are dropped at their first fragment, before Cyclone reassembles
           them (and refused when written). Per topic, subscriptions refuse smaller ones before
           deserializing them (SubscriptionOptions::max_sample_bytes: 64 MiB for images). -->
      <MaxSampleSize>256MiB</MaxSampleSize>
    </Internal>
  </Domain>
</CycloneDDS>
