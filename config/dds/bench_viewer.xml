<?xml version="1.0" encoding="UTF-8"?>
<!--
  Fast DDS profile of the viewer side of brake_bench_ros.viewer_relay (never of a bench node): UDP on the one
  LAN address the relay is given (it replaces VIEWER_ADDRESS), no shared memory, no loopback. The relay runs
  this participant in a process of its own, on a domain of its own, with publishers only: a second PC on that
  domain sees the relayed topics and finds no service and no subscription there, so nothing it sends reaches
  the bench (docs/controller.md, "Opening the bench to a second PC").
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>viewer_lan</transport_id>
      <type>UDPv4</type>
      <interfaceWhiteList>
        <address>VIEWER_ADDRESS</address>
      </interfaceWhiteList>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="brake_bench_viewer" is_default_profile="true">
    <rtps>
      <userTransports>
        <transport_id>viewer_lan</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
</profiles>
