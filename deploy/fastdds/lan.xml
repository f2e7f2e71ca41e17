<?xml version="1.0" encoding="UTF-8" ?>
<!-- A ground-control-station LAN with multicast. UDP is restricted to the one
     interface the deployer names: replace GCS_INTERFACE_ADDRESS (e.g. with
     sed, or let deploy/render-profile do it) by this host's address on the
     GCS network. Shared memory carries what stays on the host. -->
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
      <transport_descriptor>
        <transport_id>local_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="uavplan_lan" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>gcs_udp</transport_id>
          <transport_id>local_shm</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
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
