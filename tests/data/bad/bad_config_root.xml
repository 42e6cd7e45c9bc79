<settings>
  <system/>
</settings>
