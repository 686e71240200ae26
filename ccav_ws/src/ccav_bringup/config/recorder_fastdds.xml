<?xml version="1.0" encoding="UTF-8"?>
<!-- Fast DDS profile of the recorder process (ccav_bringup.recorder_node.main): readers get no
     sample-count resource limit, so the KEEP_LAST depth the recorder asks for (queue_depth) is
     the real bound; Fast DDS's default caps every reader at 5,000 samples. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <data_reader profile_name="ccav_recorder_reader" is_default_profile="true">
      <topic>
        <resourceLimitsQos>
          <max_samples>0</max_samples>
          <max_instances>0</max_instances>
          <max_samples_per_instance>0</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
    </data_reader>
  </profiles>
</dds>
