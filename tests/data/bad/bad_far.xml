<scene>
  <camera>
    <eye x="0" y="0" z="-10"/> <target x="0" y="0" z="0"/>

    <plane near="10" far="5"/>
  </camera>
</scene>
