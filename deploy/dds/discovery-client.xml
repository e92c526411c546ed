<?xml version="1.0" encoding="UTF-8" ?>
<!--
  dds_profile "discovery-client": for networks where multicast is blocked. Every Pursuit process
  is a client of one Fast DDS Discovery Server and learns of its peers from it; data then flows
  by unicast UDP between the peers themselves. Start the server on one host:
      fast-discovery-server -i 0 -l 10.0.0.1 -p 11811
  and on every host, before any command or service:
      export PURSUIT_DDS_PROFILE=discovery-client
      export PURSUIT_DISCOVERY_SERVER=10.0.0.1:11811     (port optional, default 11811)
  Pursuit fills in the server's address and port below from PURSUIT_DISCOVERY_SERVER (a host
  name is resolved to its IPv4 address). The prefix is the one `-i 0` gives the server.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>pursuit_discovery_udp</transport_id>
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
          <transport_id>pursuit_discovery_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator>
                    <udpv4>
                      <address>${PURSUIT_DISCOVERY_SERVER_ADDRESS}</address>
                      <port>${PURSUIT_DISCOVERY_SERVER_PORT}</port>
                    </udpv4>
                  </locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
