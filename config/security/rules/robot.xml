      <!-- a robot: publishes its sonar and pose, reads commands; never goals -->
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
        <publish>
          <topics><topic>@PREFIX@/sonar</topic><topic>@PREFIX@/pose</topic></topics>
        </publish>
        <subscribe>
          <topics><topic>@PREFIX@/cmd</topic></topics>
        </subscribe>
      </allow_rule>
