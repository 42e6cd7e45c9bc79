<scene>
  <camera>
    <eye x="1" y="2" z="3"/> <target x="1" y="2" z="3"/>
  </camera>
</scene>
