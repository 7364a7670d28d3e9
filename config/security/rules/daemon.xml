      <!-- fuzzynavd: reads every robot's sonar and pose and the operators' goals; commands the
           robots and reports status -->
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
        <publish>
          <topics><topic>@PREFIX@/cmd</topic><topic>@PREFIX@/status</topic></topics>
        </publish>
        <subscribe>
          <topics><topic>@PREFIX@/sonar</topic><topic>@PREFIX@/pose</topic><topic>@PREFIX@/goal</topic></topics>
        </subscribe>
      </allow_rule>
