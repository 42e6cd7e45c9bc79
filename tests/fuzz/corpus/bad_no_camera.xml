<scene>
  <background r="0" g="0" b="0"/>
</scene>
