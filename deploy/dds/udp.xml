<?xml version="1.0" encoding="UTF-8" ?>
<!--
  dds_profile "udp": UDPv4 only, no shared memory. Discovery by multicast (239.255.0.1), data by
  unicast. For hosts that share /dev/shm but not a network stack (containers, network
  namespaces: the multi-host test runs on it) and for measuring the network path on purpose.
  Across ordinary hosts "local" is as good: its shared memory only ever joins processes of one host.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>pursuit_udp</transport_id>
        <type>UDPv4</type>
        <!-- A simulator's step carries all its frames (2 x 19 KB for the head): bigger socket
             buffers lose fewer of their fragments (the kernel caps them at rmem_max/wmem_max). -->
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="pursuit">
      <rtps>
        <userTransports>
          <transport_id>pursuit_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
