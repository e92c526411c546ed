<?xml version="1.0" encoding="UTF-8" ?>
<!--
  For networks where multicast is blocked: every Pursuit process becomes a client of a Fast DDS
  Discovery Server. Start the server on one host (deploy/pursuit-discovery-server or
    fastdds discovery -i 0 -l 0.0.0.0 -p 11811
  ), set SERVER_HOST below to its address, and export on every host before starting services:
    export FASTRTPS_DEFAULT_PROFILES_FILE=/path/to/deploy/dds/discovery-client.xml
  The simpler alternative with the same effect is the environment variable
    export ROS_DISCOVERY_SERVER=SERVER_HOST:11811
  which Fast DDS 2.9 honours for every participant.
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <participant profile_name="pursuit_discovery_client" is_default_profile="true">
    <rtps>
      <builtin>
        <discovery_config>
          <discoveryProtocol>CLIENT</discoveryProtocol>
          <discoveryServersList>
            <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
              <metatrafficUnicastLocatorList>
                <locator>
                  <udpv4>
                    <address>SERVER_HOST</address>
                    <port>11811</port>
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
