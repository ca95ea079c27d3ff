<?xml version="1.0" encoding="UTF-8" ?>
<!-- Made for cyborg's ROS 2 processes (cyborg.middleware.ros2.env.dds): a participant
     that stops announcing itself leaves its peers' graphs after 4 s, not Fast DDS's 20 s,
     so a crashed module's goals end LOST within seconds. Set
     FASTDDS_DEFAULT_PROFILES_FILE (FASTRTPS_... on Jazzy) to a profile of your own and
     cyborg uses yours instead. -->
<dds>
  <profiles xmlns="http://www.eprosima.com">
    <participant profile_name="cyborg_participant" is_default_profile="true">
      <rtps>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>4</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
