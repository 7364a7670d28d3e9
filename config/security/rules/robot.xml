      <!-- a robot: publishes its sonar and pose and reads its commands, in the DDS partition
           named after its robot id only (the per-robot binding, README
           "Security"); never goals -->
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
        <publish>
          <topics><topic>@PREFIX@/sonar</topic><topic>@PREFIX@/pose</topic></topics>
@ROBOT_PARTITIONS@
        </publish>
        <subscribe>
          <topics><topic>@PREFIX@/cmd</topic></topics>
@ROBOT_PARTITIONS@
        </subscribe>
      </allow_rule>
