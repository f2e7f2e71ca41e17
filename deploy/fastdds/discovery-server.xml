<?xml version="1.0" encoding="UTF-8" ?>
<!-- Networks without multicast: every participant is a SUPER_CLIENT of one
     discovery server (`fastdds discovery -i 0 -l SERVER_ADDRESS -p 11811`, or
     any Fast DDS server). Replace SERVER_ADDRESS and GCS_INTERFACE_ADDRESS. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>gcs_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>GCS_INTERFACE_ADDRESS</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="uavplan_discovery_client" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>gcs_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SUPER_CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator>
                    <udpv4>
                      <address>SERVER_ADDRESS</address>
                      <port>11811</port>
                    </udpv4>
                  </locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
            <leaseDuration>
              <sec>3</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>0</sec>
              <nanosec>500000000</nanosec>
            </leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
