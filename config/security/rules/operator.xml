      <!-- an operator (fuzzynav-ctl): sets the goals and reads the status of its own robots; it
           and a viewer (fuzzynav-viz, which runs on an operator's identity) read those robots'
           sonar, pose, commands and goals too, never publishing them. With the per-robot binding
           all of it only in the partitions of the robots this identity is bound to
           (make-dev-pki.sh FUZZYNAV_OPERATORS); without it, in the default partition -->
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
        <publish>
          <topics><topic>@PREFIX@/goal</topic></topics>
@ROBOT_PARTITIONS@
        </publish>
        <subscribe>
          <topics><topic>@PREFIX@/status</topic><topic>@PREFIX@/goal</topic><topic>@PREFIX@/sonar</topic><topic>@PREFIX@/pose</topic><topic>@PREFIX@/cmd</topic></topics>
@ROBOT_PARTITIONS@
        </subscribe>
      </allow_rule>
      <!-- ... and the planner's internals of every robot, in the default partition (a viewer) -->
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
        <subscribe>
          <topics><topic>@PREFIX@/planner_debug</topic></topics>
        </subscribe>
      </allow_rule>
      <!-- ... and in the ROS 2 profile: goal_pose of any robot, /diagnostics (the topic names
           are not bound to operators there) -->
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
        <publish>
          <topics><topic>rt/*/goal_pose</topic></topics>
        </publish>
        <subscribe>
          <topics><topic>rt/diagnostics</topic></topics>
        </subscribe>
      </allow_rule>
