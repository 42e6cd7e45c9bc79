<scene>
  <camera>
    <eye x="0" y="0" z="-10"/> <target x="0" y="0" z="0"/>
    <plane near="1" far="100"/>
    <fov value="inf"/>
  </camera>
</scene>
