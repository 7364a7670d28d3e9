      <!-- an operator (fuzzynav-ctl): sets goals; it and a viewer (fuzzynav-viz, which runs on
           the operator's identity) read every topic of the default partition; never publishes
           sonar, pose or commands -->
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
        <publish>
          <topics><topic>@PREFIX@/goal</topic></topics>
        </publish>
        <subscribe>
          <topics><topic>@PREFIX@/status</topic><topic>@PREFIX@/goal</topic><topic>@PREFIX@/planner_debug</topic></topics>
        </subscribe>
      </allow_rule>
      <!-- ... and every robot's sonar, pose and commands, in any robot partition with the
           per-robot binding (reading only: the robots' data stays bound to them) -->
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
        <subscribe>
          <topics><topic>@PREFIX@/sonar</topic><topic>@PREFIX@/pose</topic><topic>@PREFIX@/cmd</topic></topics>
@ROBOT_PARTITIONS@
        </subscribe>
      </allow_rule>
      <!-- ... and in the ROS 2 profile: goal_pose of any robot, /diagnostics -->
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
        <publish>
          <topics><topic>rt/*/goal_pose</topic></topics>
        </publish>
        <subscribe>
          <topics><topic>rt/diagnostics</topic></topics>
        </subscribe>
      </allow_rule>
