<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Pursuit's default DDS profile (dds_profile "local"): Fast DDS's built-in transports, shared
  memory between processes of one host and UDPv4 (multicast discovery, unicast data) to every
  other host on the LAN. One host, or several hosts on one multicast-capable subnet, need nothing
  else. Every command and service takes its profile from the option dds-profile (a name or an XML
  file) or, without it, from the environment variable PURSUIT_DDS_PROFILE.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="pursuit">
      <rtps>
        <useBuiltinTransports>true</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
