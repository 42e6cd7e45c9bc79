<scene>
  <camera>
    <eye x="0" y="0" z="-10"/> <target x="0" y="0" z="0"/>

    <plane near="0" far="100"/>
  </camera>
</scene>
