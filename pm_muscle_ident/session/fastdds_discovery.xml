<?xml version="1.0" encoding="UTF-8" ?>
<!-- Fast DDS participant defaults for the processes pm_muscle starts (pm_muscle_ident/session/isolation.py).
     Discovery timing only: transports, peers and the loopback restriction stay as
     ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST sets them.  Participants that start within about
     half a second of each other otherwise often find each other only at the next periodic
     announcement, 3 s later; twenty initial announcements 0.1 s apart and a 0.5 s period make
     a node's start-up a second or two, every time. -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <participant profile_name="pm_muscle_fast_discovery" is_default_profile="true">
    <rtps>
      <builtin>
        <discovery_config>
          <initialAnnouncements>
            <count>20</count>
            <period><sec>0</sec><nanosec>100000000</nanosec></period>
          </initialAnnouncements>
          <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
        </discovery_config>
      </builtin>
    </rtps>
  </participant>
</profiles>
