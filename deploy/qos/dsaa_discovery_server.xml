<?xml version="1.0" encoding="UTF-8"?>
<!-- The Fast DDS discovery server for networks without multicast (docs/deployment.md,
     "Discovery server"): run on one box as
       fast-discovery-server -x deploy/qos/dsaa_discovery_server.xml
     with the services of every box started with DSAA_DISCOVERY_SERVERS=10.0.0.2:11811.
     10.0.0.2 is this box's address on the link (both places below; edit them together).
     The whitelist matters: without one the server answers the clients of its own box on
     127.0.0.1, where their link-only sockets do not listen, and they never discover. Server id
     0: the prefix is Fast DDS's default for id 0 (the first entry of DSAA_DISCOVERY_SERVERS). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>dsaa_ds_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>10.0.0.2</address></interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="dsaa_discovery_server" is_default_profile="true">
      <rtps>
        <prefix>44.53.00.5f.45.50.52.4f.53.49.4d.41</prefix>
        <userTransports><transport_id>dsaa_ds_udp</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config><discoveryProtocol>SERVER</discoveryProtocol></discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>10.0.0.2</address><port>11811</port></udpv4></locator>
          </metatrafficUnicastLocatorList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
