<scene>
  <camera>
    <eye x="0" y="0" z="-10" w="1"/> <target x="0" y="0" z="0"/>
  </camera>
  <cone radius="1"/>
  <sphere colour="red"> <position x="0" y="0" z="0"/> <radius value="1"/> </sphere>
  <light> <position x="0" y="5" z="0"/> <flicker/> </light>
</scene>
