<?xml version="1.0" encoding="UTF-8"?>
<!--
  Fast DDS profile of the bench graph (applied by brake_bench_ros.runner.run_node to every node, and by
  `brake-bench up`, through FASTRTPS_DEFAULT_PROFILES_FILE unless the operator sets that variable).
  The graph talks over shared memory and the loopback interface only: no socket listens or sends on any
  other interface, so no other host can discover or command the bench, with or without static peers.
  Participants that announce another host are ignored as well (FILTER_DIFFERENT_HOST).
  Viewing from a second PC: docs/controller.md ("Opening the bench to a second PC").
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>bench_shm</transport_id>
      <type>SHM</type>
    </transport_descriptor>
    <transport_descriptor>
      <transport_id>bench_loopback</transport_id>
      <type>UDPv4</type>
      <interfaceWhiteList>
        <address>127.0.0.1</address>
      </interfaceWhiteList>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="brake_bench_localhost" is_default_profile="true">
    <rtps>
      <userTransports>
        <transport_id>bench_shm</transport_id>
        <transport_id>bench_loopback</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
      <builtin>
        <discovery_config>
          <ignoreParticipantFlags>FILTER_DIFFERENT_HOST</ignoreParticipantFlags>
        </discovery_config>
      </builtin>
    </rtps>
  </participant>
</profiles>
