<?xml version="1.0" encoding="UTF-8"?>
<!--
  pats loopback-only Cyclone DDS configuration (Cyclone DDS 0.10).
  Used by the embedded default (operator + executor + sim on one machine) and by the tests:
  everything stays on the loopback interface, nothing is multicast, discovery is unicast to
  127.0.0.1 over the participant-index port range. Selected through CYCLONEDDS_URI unless the
  user has set their own; the domain id comes from the program's flag or ROS_DOMAIN_ID.
-->
<CycloneDDS xmlns="https://cdds.io/config"
            xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
            xsi:schemaLocation="https://cdds.io/config https://raw.githubusercontent.com/eclipse-cyclonedds/cyclonedds/releases/0.10.x/etc/cyclonedds.xsd">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo" />
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <!-- Loopback has a 64 kB MTU: large datagrams mean far fewer packets per 9.8 MB cloud. -->
      <MaxMessageSize>65500B</MaxMessageSize>
      <!-- Fragments of (almost) a whole datagram: a 9.8 MB cloud is ~160 packets, not ~7000. -->
      <FragmentSize>62000B</FragmentSize>
    </General>
    <Discovery>
      <!-- Without multicast, peers are found by sending SPDP to the unicast ports of
           participant indices 0..MaxAutoParticipantIndex on 127.0.0.1. -->
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1" />
      </Peers>
    </Discovery>
    <Internal>
      <!-- Large best-effort samples arrive as bursts of fragments: a deep socket buffer keeps
           the kernel from dropping them while the receive thread is busy. -->
      <SocketReceiveBufferSize min="default" max="32MB" />
      <SocketSendBufferSize min="default" max="4MB" />
      <!-- One receive thread ("recv") for every socket: it is the thread that must keep the
           socket drained while a 9.8 MB cloud (more than the 8 MB a stock Linux grants a socket)
           arrives, and only "recv" can be given a scheduling class in Cyclone 0.10. Programs
           that may create SCHED_FIFO threads append a Threads section making it realtime
           (useLoopbackConfigUnlessUserSet, dds_environment.hpp). -->
      <MultipleReceiveThreads>false</MultipleReceiveThreads>
    </Internal>
  </Domain>
</CycloneDDS>
