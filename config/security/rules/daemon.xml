      <!-- fuzzynavd: reads every robot's sonar and pose and the operators' goals, and commands
           every robot and reports its status, in any robot partition (the pattern "*" with the
           per-robot binding; without it, in the default partition) -->
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
        <publish>
          <topics><topic>@PREFIX@/cmd</topic><topic>@PREFIX@/status</topic></topics>
@ROBOT_PARTITIONS@
        </publish>
        <subscribe>
          <topics><topic>@PREFIX@/sonar</topic><topic>@PREFIX@/pose</topic><topic>@PREFIX@/goal</topic></topics>
@ROBOT_PARTITIONS@
        </subscribe>
      </allow_rule>
      <!-- ... and the planner's internals (for viewers), in the default partition -->
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
        <publish>
          <topics><topic>@PREFIX@/planner_debug</topic></topics>
        </publish>
      </allow_rule>
      <!-- ... and in the ROS 2 profile: every robot namespace's inputs and commands, and
           /diagnostics -->
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
        <publish>
          <topics><topic>rt/*/cmd_vel</topic><topic>rt/diagnostics</topic></topics>
        </publish>
        <subscribe>
          <topics><topic>rt/*/scan</topic><topic>rt/*/range</topic><topic>rt/*/odom</topic><topic>rt/*/goal_pose</topic></topics>
        </subscribe>
      </allow_rule>
